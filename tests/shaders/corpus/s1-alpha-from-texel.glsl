#version 330
// expect: fail
// differs: textured sphere, alpha 0.6
// The texture has an alpha channel, so I thought it belongs in the opacity too.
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
    vec4 texel = texture(diffuse_texture, v2f_texCoord);
    fragmentColor = vec4(texel.rgb * material_diffuse_color, texel.a * material_alpha);
}
