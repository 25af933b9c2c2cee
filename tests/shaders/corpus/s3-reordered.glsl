#version 330
// expect: pass
// the products in another order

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
    vec3 kd = material_diffuse_color * texture(diffuse_texture, v2f_texCoord).rgb;
    vec3 wi = normalize(viewSpaceLightPosition - v2f_viewSpacePosition);
    vec3 n = normalize(v2f_viewSpaceNormal);
    float cosine = max(0.0, dot(wi, n));
    fragmentColor = vec4(kd * (lightColourAndIntensity * cosine), material_alpha);
}
