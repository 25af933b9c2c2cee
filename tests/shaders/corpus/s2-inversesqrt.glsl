#version 330
// expect: pass
// normalizing with inversesqrt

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
    vec3 n = v2f_viewSpaceNormal * inversesqrt(dot(v2f_viewSpaceNormal, v2f_viewSpaceNormal));
    vec3 d = viewSpaceLightPosition - v2f_viewSpacePosition;
    vec3 l = d * inversesqrt(dot(d, d));
    float cosTheta = max(dot(l, n), 0.0);
    fragmentColor = vec4(lightColourAndIntensity * cosTheta, material_alpha);
}
