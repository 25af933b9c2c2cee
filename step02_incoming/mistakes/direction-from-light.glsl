#version 330
//! mistake: the direction is from the light to the point, not from the point to the light
//! section: 2. Incoming direct light
//! replace: safeNormalize(viewSpaceLightPosition - v2f_viewSpacePosition)
//! with: safeNormalize(v2f_viewSpacePosition - viewSpaceLightPosition)
//! The cosine needs the direction towards the light: this one lights the far side.
//! This file is the step's shaders/fragment.glsl with that one replacement (tested);
//! the check applies the same replacement to the later steps' shaders.
// §2 Incoming direct light: how much of the light arrives at the shaded point.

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

// normalize(v) is undefined for a zero vector: keep it zero (no direction) instead.
vec3 safeNormalize(vec3 v)
{
    return dot(v, v) > 0.0 ? normalize(v) : vec3(0.0);
}

void main()
{
    vec3 materialDiffuse = texture(diffuse_texture, v2f_texCoord).xyz * material_diffuse_color;

    // §2: the direction to the light, and the share of its light that arrives, which
    // is the cosine of the angle between the normal and that direction.
    // The light exactly at the shaded point has no direction: it then sends no light.
    vec3 viewSpaceDirToLight = safeNormalize(v2f_viewSpacePosition - viewSpaceLightPosition);
    // Interpolation does not keep the normal unit length: normalize again.
    // A zero normal (a degenerate mesh) has no orientation: it then receives no direct light.
    vec3 viewSpaceNormal = safeNormalize(v2f_viewSpaceNormal);
    float incomingIntensity = max(0.0, dot(viewSpaceNormal, viewSpaceDirToLight));
    vec3 incomingLight = incomingIntensity * lightColourAndIntensity;

    fragmentColor = vec4(incomingLight, material_alpha);
}
