#version 330
// §1 The lab's template shader, where the exercises start: the inputs and uniforms are
// all there; main() does not use them yet. Write the diffuse reflectance to the output:
// the texture `diffuse_texture` sampled at `v2f_texCoord`, times `material_diffuse_color`.

// Interpolated input from the vertex shader
in VertexData
{
    vec3 v2f_viewSpaceNormal;
    vec3 v2f_viewSpacePosition;
    vec2 v2f_texCoord;
};

// Material properties set by ObjModel.
uniform vec3 material_diffuse_color;
uniform float material_alpha; // Note: represents opacity
uniform vec3 material_specular_color;
uniform vec3 material_emissive_color;
uniform float material_specular_exponent;

// Textures set by ObjModel
uniform sampler2D diffuse_texture;
uniform sampler2D specular_texture;

// Other uniforms used by the shader
uniform vec3 viewSpaceLightPosition;
uniform vec3 lightColourAndIntensity;
uniform vec3 ambientLightColourAndIntensity;

out vec4 fragmentColor;

void main()
{
    fragmentColor = vec4(1.0, 1.0, 1.0, material_alpha);
}
