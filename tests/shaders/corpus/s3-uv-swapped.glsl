#version 330
// expect: fail
// differs: only where a texture shows
// differs: the diffuse texture's lookup
// Lambert, with u and v mixed up in the texture lookup.
in VertexData
{
    vec3 v2f_viewSpaceNormal;
    vec3 v2f_viewSpacePosition;
    vec2 v2f_texCoord;
};

uniform vec3 material_diffuse_color;
uniform float material_alpha;
uniform sampler2D diffuse_texture;
uniform vec3 viewSpaceLightPosition;
uniform vec3 lightColourAndIntensity;

out vec4 fragmentColor;

void main()
{
    vec3 n = normalize(v2f_viewSpaceNormal);
    vec3 l = normalize(viewSpaceLightPosition - v2f_viewSpacePosition);
    vec3 E_in = max(dot(n, l), 0.0) * lightColourAndIntensity;
    vec3 albedo = texture(diffuse_texture, v2f_texCoord.yx).rgb * material_diffuse_color;
    fragmentColor = vec4(E_in * albedo, material_alpha);
}
