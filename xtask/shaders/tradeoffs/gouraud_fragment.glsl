#version 330
// Trade-off variant (xtask/shaders/tradeoffs): the fragment shader of Gouraud shading
// (gouraud_vertex.glsl computes the light per vertex). Per pixel it only applies the
// diffuse texture and colour to the interpolated light; `#define STEP n` is added.

in GouraudData
{
    vec3 v2f_diffuseLight;
    vec3 v2f_specularLight;
    vec2 v2f_texCoord;
};

uniform vec3 material_diffuse_color;
uniform float material_alpha;
uniform vec3 material_emissive_color;
uniform sampler2D diffuse_texture;

out vec4 fragmentColor;

void main()
{
    vec3 materialDiffuse = texture(diffuse_texture, v2f_texCoord).xyz * material_diffuse_color;
    vec3 outgoingLight = v2f_diffuseLight * materialDiffuse + v2f_specularLight;
#if STEP >= 9
    outgoingLight += material_emissive_color;
#endif
    fragmentColor = vec4(outgoingLight, material_alpha);
}
