#version 330
// expect: fail
// the factor as n/2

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

out vec4 fragmentColor;

void main()
{
    vec3 kd = texture(diffuse_texture, v2f_texCoord).rgb * material_diffuse_color;
    vec3 ks = texture(specular_texture, v2f_texCoord).rgb * material_specular_color;
    vec3 n = normalize(v2f_viewSpaceNormal);
    vec3 l = normalize(viewSpaceLightPosition - v2f_viewSpacePosition);
    vec3 v = normalize(-v2f_viewSpacePosition);
    vec3 Li = lightColourAndIntensity * max(dot(n, l), 0.0);
    vec3 h = normalize(l + v);
    float normalization = material_specular_exponent / 2.0;
    float spec = normalization * pow(max(dot(n, h), 0.0), material_specular_exponent);
    fragmentColor = vec4((Li + ambientLightColourAndIntensity) * kd + Li * spec * ks, material_alpha);
}
