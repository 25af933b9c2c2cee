#version 330
// expect: fail, named srgb-encoded-twice or none
// the exact sRGB curve applied by hand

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

vec3 toSrgb(vec3 c)
{
    vec3 low = c * 12.92;
    vec3 high = 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055;
    return mix(low, high, step(vec3(0.0031308), c));
}

void main()
{
    vec3 kd = texture(diffuse_texture, v2f_texCoord).rgb * material_diffuse_color;
    vec3 n = normalize(v2f_viewSpaceNormal);
    vec3 l = normalize(viewSpaceLightPosition - v2f_viewSpacePosition);
    vec3 colour = (max(dot(n, l), 0.0) * lightColourAndIntensity + ambientLightColourAndIntensity) * kd;
    fragmentColor = vec4(toSrgb(colour), material_alpha);
}
