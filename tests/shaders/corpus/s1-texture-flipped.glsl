#version 330
// expect: fail
// differs: only where a texture shows
// differs: the diffuse texture's lookup
// Images are stored top row first, so I flipped v (the lab's loader already does).
in VertexData
{
    vec3 v2f_viewSpaceNormal;
    vec3 v2f_viewSpacePosition;
    vec2 v2f_texCoord;
};

uniform vec3 material_diffuse_color;
uniform float material_alpha;
uniform sampler2D diffuse_texture;

out vec4 fragmentColor;

void main()
{
    vec2 uv = vec2(v2f_texCoord.x, 1.0 - v2f_texCoord.y);
    vec3 kd = material_diffuse_color * texture(diffuse_texture, uv).rgb;
    fragmentColor = vec4(kd, material_alpha);
}
