#version 330
//! mistake: Fresnel is computed on the angle between the normal and the eye direction, not the half vector's
//! section: 7. Fresnel reflection
//! replace: max(0.0, dot(viewSpaceDirToLight, halfVector))
//! with: max(0.0, dot(viewSpaceNormal, viewSpaceDirToEye))
//! For the highlight the facets' normal is the half vector: the angle is the one between it and the light.
//! This file is the step's shaders/fragment.glsl with that one replacement (tested);
//! the check applies the same replacement to the later steps' shaders.
// §7 Fresnel reflection: every surface becomes a mirror at grazing angles.

// Interpolated input from the vertex shader
in VertexData
{
    vec3 v2f_viewSpaceNormal;
    vec3 v2f_viewSpacePosition;
    vec2 v2f_texCoord;
};

// Material properties set by ObjModel.
uniform vec3 material_diffuse_color;
uniform float material_alpha; // Note: represents opacity
uniform vec3 material_specular_color;
uniform vec3 material_emissive_color;
uniform float material_specular_exponent;

// Textures set by ObjModel
uniform sampler2D diffuse_texture;
uniform sampler2D specular_texture;

// Other uniforms used by the shader
uniform vec3 viewSpaceLightPosition;
uniform vec3 lightColourAndIntensity;
uniform vec3 ambientLightColourAndIntensity;

out vec4 fragmentColor;

// §7: Schlick's approximation of the Fresnel reflectance, from the reflectance seen
// straight on (r0) and the cosine of the angle of incidence.
vec3 fresnelSchlick(vec3 r0, float cosAngle)
{
    // A dot product of unit vectors can round above 1, and pow(x < 0, y) is undefined.
    return r0 + (vec3(1.0) - r0) * pow(max(0.0, 1.0 - cosAngle), 5.0);
}

// normalize(v) is undefined for a zero vector: keep it zero (no direction) instead.
vec3 safeNormalize(vec3 v)
{
    return dot(v, v) > 0.0 ? normalize(v) : vec3(0.0);
}

void main()
{
    vec3 materialDiffuse = texture(diffuse_texture, v2f_texCoord).xyz * material_diffuse_color;

    // §2: the direction to the light, and the share of its light that arrives, which
    // is the cosine of the angle between the normal and that direction.
    // The light exactly at the shaded point has no direction: it then sends no light.
    vec3 viewSpaceDirToLight = safeNormalize(viewSpaceLightPosition - v2f_viewSpacePosition);
    // Interpolation does not keep the normal unit length: normalize again.
    // A zero normal (a degenerate mesh) has no orientation: it then receives no direct light.
    vec3 viewSpaceNormal = safeNormalize(v2f_viewSpaceNormal);
    float incomingIntensity = max(0.0, dot(viewSpaceNormal, viewSpaceDirToLight));
    vec3 incomingLight = incomingIntensity * lightColourAndIntensity;

    // §5: Blinn-Phong. The half vector between the directions to the eye (at the
    // view-space origin) and to the light is the normal of the facets that reflect
    // light towards the eye.
    vec3 viewSpaceDirToEye = normalize(-v2f_viewSpacePosition);
    // A light exactly opposite the eye direction leaves no half vector: then no highlight.
    vec3 halfVector = safeNormalize(viewSpaceDirToEye + viewSpaceDirToLight);
    // §6: a tighter highlight must be brighter to reflect the same energy.
    float specularNormalizationFactor = (material_specular_exponent + 2.0) / 2.0;
    float cosHalfNormal = max(0.0, dot(halfVector, viewSpaceNormal));
    // pow(0, y) is undefined for y <= 0: a facet facing away reflects nothing at any exponent.
    float specularIntensity = specularNormalizationFactor *
        (cosHalfNormal > 0.0 ? pow(cosHalfNormal, material_specular_exponent) : 0.0);
    vec3 materialSpecular =
        texture(specular_texture, v2f_texCoord).xyz * material_specular_color;
    // §7: the angle of incidence on the facets that reflect towards the eye is the
    // angle between the direction to the light and the half vector.
    vec3 fresnelSpecular =
        fresnelSchlick(materialSpecular, max(0.0, dot(viewSpaceNormal, viewSpaceDirToEye)));

    vec3 outgoingLight =
        (incomingLight + ambientLightColourAndIntensity) * materialDiffuse +
        incomingLight * specularIntensity * fresnelSpecular;
    fragmentColor = vec4(outgoingLight, material_alpha);
}
