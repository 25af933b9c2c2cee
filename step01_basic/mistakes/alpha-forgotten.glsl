#version 330
//! mistake: the material's alpha (opacity) is not written: the colour's alpha is 1
//! section: 1. The basic shader setup
//! replace: , material_alpha);
//! with: , 1.0);
//! The fourth component of the colour is the material's opacity, `material_alpha`.
//! This file is the step's shaders/fragment.glsl with that one replacement (tested);
//! the check applies the same replacement to the later steps' shaders.
// §1 The basic shader setup: the colour of a fragment is its material's diffuse
// reflectance, a texture times a colour (a material without a texture gets white).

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
    vec3 materialDiffuse = texture(diffuse_texture, v2f_texCoord).xyz * material_diffuse_color;

    fragmentColor = vec4(materialDiffuse, 1.0);
}
