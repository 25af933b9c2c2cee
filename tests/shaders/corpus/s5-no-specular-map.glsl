#version 330
// expect: fail
// differs: the specular map's lookup
// Blinn-Phong with the specular colour straight from the material: no map.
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
uniform vec3 viewSpaceLightPosition;
uniform vec3 lightColourAndIntensity;
uniform vec3 ambientLightColourAndIntensity;

out vec4 fragmentColor;

void main()
{
    vec3 n = normalize(v2f_viewSpaceNormal);
    vec3 toLight = normalize(viewSpaceLightPosition - v2f_viewSpacePosition);
    vec3 toEye = normalize(-v2f_viewSpacePosition);
    vec3 light = max(0.0, dot(n, toLight)) * lightColourAndIntensity;
    vec3 kd = texture(diffuse_texture, v2f_texCoord).rgb * material_diffuse_color;
    vec3 h = normalize(toLight + toEye);
    float nh = max(0.0, dot(n, h));
    float spec = nh > 0.0 ? pow(nh, material_specular_exponent) : 0.0;
    vec3 colour = (light + ambientLightColourAndIntensity) * kd
        + light * spec * material_specular_color;
    fragmentColor = vec4(colour, material_alpha);
}
