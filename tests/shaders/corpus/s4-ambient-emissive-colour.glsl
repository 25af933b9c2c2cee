#version 330
// expect: fail, named previous-step
// differs: this section's term adds nothing anywhere
// Ambient light reflected with the wrong material colour (emissive is black here).
in VertexData
{
    vec3 v2f_viewSpaceNormal;
    vec3 v2f_viewSpacePosition;
    vec2 v2f_texCoord;
};

uniform vec3 material_diffuse_color;
uniform float material_alpha;
uniform vec3 material_emissive_color;
uniform sampler2D diffuse_texture;
uniform vec3 viewSpaceLightPosition;
uniform vec3 lightColourAndIntensity;
uniform vec3 ambientLightColourAndIntensity;

out vec4 fragmentColor;

void main()
{
    vec3 normal = normalize(v2f_viewSpaceNormal);
    vec3 lightDir = normalize(viewSpaceLightPosition - v2f_viewSpacePosition);
    float cosTheta = max(0.0, dot(normal, lightDir));
    vec3 diffuseColour = material_diffuse_color * texture(diffuse_texture, v2f_texCoord).rgb;
    vec3 direct = cosTheta * lightColourAndIntensity * diffuseColour;
    vec3 ambient = ambientLightColourAndIntensity * material_emissive_color;
    fragmentColor = vec4(direct + ambient, material_alpha);
}
