#version 330
// expect: fail
// differs: made, but differs
// emissive times the incoming light (made, but differs)

in VertexData
{
    vec3 v2f_viewSpaceNormal;
    vec3 v2f_viewSpacePosition;
    vec2 v2f_texCoord;
};

uniform vec3 material_diffuse_color;
uniform float material_alpha;
uniform vec3 material_specular_color;
uniform vec3 material_emissive_color;
uniform float material_specular_exponent;
uniform sampler2D diffuse_texture;
uniform sampler2D specular_texture;
uniform vec3 viewSpaceLightPosition;
uniform vec3 lightColourAndIntensity;
uniform vec3 ambientLightColourAndIntensity;
uniform samplerCube environmentCubeTexture;
uniform mat3 viewToWorldRotationTransform;

out vec4 fragmentColor;

vec3 schlick(vec3 f0, float cosTheta)
{
    return mix(f0, vec3(1.0), pow(1.0 - cosTheta, 5.0));
}

void main()
{
    vec3 kd = texture(diffuse_texture, v2f_texCoord).rgb * material_diffuse_color;
    vec3 ks = texture(specular_texture, v2f_texCoord).rgb * material_specular_color;
    vec3 n = normalize(v2f_viewSpaceNormal);
    vec3 l = normalize(viewSpaceLightPosition - v2f_viewSpacePosition);
    vec3 v = normalize(-v2f_viewSpacePosition);
    vec3 Li = lightColourAndIntensity * max(dot(n, l), 0.0);
    vec3 h = normalize(l + v);
    float spec = ((material_specular_exponent + 2.0) / 2.0) * pow(max(dot(n, h), 0.0), material_specular_exponent);
    vec3 F = schlick(ks, max(dot(l, h), 0.0));
    vec3 Fe = schlick(ks, max(dot(v, n), 0.0));
    vec3 envColour = texture(environmentCubeTexture, viewToWorldRotationTransform * reflect(-v, n)).rgb;
    vec3 colour = (Li + ambientLightColourAndIntensity) * kd + Li * spec * F + envColour * Fe + material_emissive_color * Li;
    fragmentColor = vec4(colour, material_alpha);
}
