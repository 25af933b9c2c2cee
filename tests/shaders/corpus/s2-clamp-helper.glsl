#version 330
// expect: pass
// a helper function, clamp instead of max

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

float lambertCosine(vec3 n, vec3 l)
{
    return clamp(dot(n, l), 0.0, 1.0);
}

void main()
{
    vec3 toLight = normalize(viewSpaceLightPosition - v2f_viewSpacePosition);
    vec3 n = normalize(v2f_viewSpaceNormal);
    fragmentColor = vec4(lambertCosine(n, toLight) * lightColourAndIntensity, material_alpha);
}
