#version 330
// A runaway shader for the check's tests: the loops' conditions depend on a uniform, so
// the compiler cannot remove them, and they never end (material_alpha is never negative)
// where a driver does not cap loops.
// llvmpipe stops a loop after 65535 turns, so there it ends, but only after many
// seconds per frame: far past the time cap the tests give it.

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

    float steps = 0.0;
    while (material_alpha >= 0.0 && steps >= 0.0)
    {
        for (int i = 0; i < 4096; i++)
        {
            steps += fract(sin(steps) * 43758.5453);
        }
    }
    fragmentColor = vec4(materialDiffuse * min(steps, 1.0), material_alpha);
}
