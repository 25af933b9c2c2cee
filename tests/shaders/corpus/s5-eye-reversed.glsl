#version 330
// expect: fail, named previous-step
// differs: this section's term adds
// The highlight from the half vector, but the eye direction points away from the eye.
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

void main()
{
    vec3 N = normalize(v2f_viewSpaceNormal);
    vec3 L = normalize(viewSpaceLightPosition - v2f_viewSpacePosition);
    vec3 V = normalize(v2f_viewSpacePosition);
    vec3 incoming = max(0.0, dot(N, L)) * lightColourAndIntensity;
    vec3 diffuse = texture(diffuse_texture, v2f_texCoord).xyz * material_diffuse_color;
    vec3 specular = texture(specular_texture, v2f_texCoord).xyz * material_specular_color;
    vec3 H = normalize(L + V);
    float highlight = pow(max(0.0, dot(N, H)), material_specular_exponent);
    vec3 result = (incoming + ambientLightColourAndIntensity) * diffuse
        + incoming * highlight * specular;
    fragmentColor = vec4(result, material_alpha);
}
