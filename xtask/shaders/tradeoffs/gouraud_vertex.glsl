#version 330
// Trade-off variant (xtask/shaders/tradeoffs): Gouraud shading, the lighting of steps 5
// to 9 computed once per vertex instead of once per pixel. This is common's vertex
// shader with the step's fragment-shader lighting moved in; the `tradeoffs` tool puts
// `#define STEP n` after the #version line. The textures stay per pixel: the diffuse
// texture is applied in gouraud_fragment.glsl, so only the lighting is per vertex.

in vec3 positionAttribute;
in vec3 normalAttribute;
in vec2 texCoordAttribute;

uniform mat4 modelToClipTransform;
uniform mat4 modelToViewTransform;
uniform mat3 modelToViewNormalTransform;

uniform vec3 material_specular_color;
uniform float material_specular_exponent;
uniform sampler2D specular_texture;

uniform vec3 viewSpaceLightPosition;
uniform vec3 lightColourAndIntensity;
uniform vec3 ambientLightColourAndIntensity;

#if STEP >= 8
uniform samplerCube environmentCubeTexture;
uniform mat3 viewToWorldRotationTransform;
#endif

// The light interpolated over the triangle: what multiplies the diffuse reflectance,
// and what is added to it.
out GouraudData
{
    vec3 v2f_diffuseLight;
    vec3 v2f_specularLight;
    vec2 v2f_texCoord;
};

vec3 fresnelSchlick(vec3 r0, float cosAngle)
{
    return r0 + (vec3(1.0) - r0) * pow(max(0.0, 1.0 - cosAngle), 5.0);
}

vec3 safeNormalize(vec3 v)
{
    return dot(v, v) > 0.0 ? normalize(v) : vec3(0.0);
}

void main()
{
    gl_Position = modelToClipTransform * vec4(positionAttribute, 1.0);
    vec3 viewSpaceNormal = safeNormalize(modelToViewNormalTransform * normalAttribute);
    vec3 viewSpacePosition = (modelToViewTransform * vec4(positionAttribute, 1.0)).xyz;

    // From here on the step's fragment shader, with the vertex's position and normal.
    vec3 viewSpaceDirToLight = safeNormalize(viewSpaceLightPosition - viewSpacePosition);
    float incomingIntensity = max(0.0, dot(viewSpaceNormal, viewSpaceDirToLight));
    vec3 incomingLight = incomingIntensity * lightColourAndIntensity;

    vec3 viewSpaceDirToEye = normalize(-viewSpacePosition);
    vec3 halfVector = safeNormalize(viewSpaceDirToEye + viewSpaceDirToLight);
#if STEP >= 6
    float specularNormalizationFactor = (material_specular_exponent + 2.0) / 2.0;
#else
    float specularNormalizationFactor = 1.0;
#endif
    float cosHalfNormal = max(0.0, dot(halfVector, viewSpaceNormal));
    float specularIntensity = specularNormalizationFactor *
        (cosHalfNormal > 0.0 ? pow(cosHalfNormal, material_specular_exponent) : 0.0);
    // A vertex shader has no screen-space derivatives: the specular map's top level.
    vec3 materialSpecular =
        textureLod(specular_texture, texCoordAttribute, 0.0).xyz * material_specular_color;
#if STEP >= 7
    vec3 fresnelSpecular =
        fresnelSchlick(materialSpecular, max(0.0, dot(viewSpaceDirToLight, halfVector)));
#else
    vec3 fresnelSpecular = materialSpecular;
#endif

    v2f_diffuseLight = incomingLight + ambientLightColourAndIntensity;
    v2f_specularLight = incomingLight * specularIntensity * fresnelSpecular;
#if STEP >= 8
    vec3 worldSpaceReflectionDir =
        viewToWorldRotationTransform * reflect(-viewSpaceDirToEye, viewSpaceNormal);
    vec3 envSample = textureLod(environmentCubeTexture, worldSpaceReflectionDir, 0.0).xyz;
    vec3 fresnelSpecularEye =
        fresnelSchlick(materialSpecular, max(0.0, dot(viewSpaceDirToEye, viewSpaceNormal)));
    v2f_specularLight += envSample * fresnelSpecularEye;
#endif
    v2f_texCoord = texCoordAttribute;
}
