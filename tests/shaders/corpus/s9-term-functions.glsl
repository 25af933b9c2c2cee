#version 330
// expect: pass
// one function per term

in VertexData
{
    vec3 v2f_viewSpaceNormal;
    vec3 v2f_viewSpacePosition;
    vec2 v2f_texCoord;
};

uniform vec3 material_diffuse_color;
uniform float material_alpha;
uniform vec3 material_specular_color;
uniform vec3 material_emissive_color;
uniform float material_specular_exponent;
uniform sampler2D diffuse_texture;
uniform sampler2D specular_texture;
uniform vec3 viewSpaceLightPosition;
uniform vec3 lightColourAndIntensity;
uniform vec3 ambientLightColourAndIntensity;
uniform samplerCube environmentCubeTexture;
uniform mat3 viewToWorldRotationTransform;

out vec4 fragmentColor;

vec3 schlick(vec3 r0, float c) { return r0 + (vec3(1.0) - r0) * pow(clamp(1.0 - c, 0.0, 1.0), 5.0); }

vec3 diffuseTerm(vec3 kd, vec3 Li) { return kd * (Li + ambientLightColourAndIntensity); }

vec3 specularTerm(vec3 ks, vec3 n, vec3 l, vec3 v, vec3 Li)
{
    vec3 h = normalize(l + v);
    float e = material_specular_exponent;
    return Li * (0.5 * e + 1.0) * pow(max(dot(n, h), 0.0), e) * schlick(ks, dot(l, h));
}

vec3 mirrorTerm(vec3 ks, vec3 n, vec3 v)
{
    vec3 r = viewToWorldRotationTransform * reflect(-v, n);
    return texture(environmentCubeTexture, r).rgb * schlick(ks, dot(v, n));
}

void main()
{
    vec3 kd = texture(diffuse_texture, v2f_texCoord).rgb * material_diffuse_color;
    vec3 ks = texture(specular_texture, v2f_texCoord).rgb * material_specular_color;
    vec3 n = normalize(v2f_viewSpaceNormal);
    vec3 l = normalize(viewSpaceLightPosition - v2f_viewSpacePosition);
    vec3 v = normalize(-v2f_viewSpacePosition);
    vec3 Li = lightColourAndIntensity * max(dot(n, l), 0.0);
    vec3 colour = diffuseTerm(kd, Li) + specularTerm(ks, n, l, v, Li) + mirrorTerm(ks, n, v)
        + material_emissive_color;
    fragmentColor = vec4(colour, material_alpha);
}
