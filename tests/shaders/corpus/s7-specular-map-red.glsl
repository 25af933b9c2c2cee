#version 330
// expect: fail
// differs: the specular map's lookup
// Fresnel done right, but only the red channel of the specular map is used.
in VertexData
{
    vec3 v2f_viewSpaceNormal;
    vec3 v2f_viewSpacePosition;
    vec2 v2f_texCoord;
};

uniform vec3 material_diffuse_color;
uniform float material_alpha;
uniform vec3 material_specular_color;
uniform float material_specular_exponent;
uniform sampler2D diffuse_texture;
uniform sampler2D specular_texture;
uniform vec3 viewSpaceLightPosition;
uniform vec3 lightColourAndIntensity;
uniform vec3 ambientLightColourAndIntensity;

out vec4 fragmentColor;

vec3 schlick(vec3 f0, float c)
{
    return f0 + (1.0 - f0) * pow(clamp(1.0 - c, 0.0, 1.0), 5.0);
}

void main()
{
    vec3 n = normalize(v2f_viewSpaceNormal);
    vec3 wi = normalize(viewSpaceLightPosition - v2f_viewSpacePosition);
    vec3 wo = normalize(-v2f_viewSpacePosition);
    vec3 h = normalize(wi + wo);
    vec3 Li = max(dot(n, wi), 0.0) * lightColourAndIntensity;
    vec3 kd = texture(diffuse_texture, v2f_texCoord).rgb * material_diffuse_color;
    vec3 ks = texture(specular_texture, v2f_texCoord).r * material_specular_color;
    float nh = max(dot(n, h), 0.0);
    float n_s = material_specular_exponent;
    float D = nh > 0.0 ? (n_s + 2.0) / 2.0 * pow(nh, n_s) : 0.0;
    vec3 F = schlick(ks, max(dot(wi, h), 0.0));
    vec3 Lo = (Li + ambientLightColourAndIntensity) * kd + Li * D * F;
    fragmentColor = vec4(Lo, material_alpha);
}
