#version 330
// Trade-off variant (xtask/shaders/tradeoffs): step07_fresnel's shader with the exact
// Fresnel equations. Diff it with step07_fresnel/shaders/fragment.glsl to see the one change.
// §7 Fresnel reflection: every surface becomes a mirror at grazing angles.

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

// Trade-off variant: the Fresnel equations instead of Schlick's approximation, for
// light from air onto a surface of complex index of refraction n + ik per channel
// (k = 0 for a dielectric), unpolarised: the mean of the s and p reflectances. Real
// arithmetic as in PBRT's FrConductor; xtask/src/tradeoffs_math.rs has the same in f64.
// The index replaces the material's specular colour; the specular map still scales it.
uniform vec3 fresnelIorN;
uniform vec3 fresnelIorK;

vec3 fresnelEquations(float cosAngle)
{
    float cos2 = cosAngle * cosAngle;
    float sin2 = 1.0 - cos2;
    vec3 n2 = fresnelIorN * fresnelIorN;
    vec3 k2 = fresnelIorK * fresnelIorK;
    vec3 t0 = n2 - k2 - vec3(sin2);
    vec3 a2PlusB2 = sqrt(t0 * t0 + 4.0 * n2 * k2);
    vec3 t1 = a2PlusB2 + vec3(cos2);
    vec3 a = sqrt(max(vec3(0.0), 0.5 * (a2PlusB2 + t0)));
    vec3 t2 = 2.0 * cosAngle * a;
    vec3 rs = (t1 - t2) / (t1 + t2);
    vec3 t3 = cos2 * a2PlusB2 + vec3(sin2 * sin2);
    vec3 t4 = t2 * sin2;
    vec3 rp = rs * (t3 - t4) / (t3 + t4);
    return 0.5 * (rs + rp);
}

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
    vec3 viewSpaceDirToLight = safeNormalize(viewSpaceLightPosition - v2f_viewSpacePosition);
    // Interpolation does not keep the normal unit length: normalize again.
    // A zero normal (a degenerate mesh) has no orientation: it then receives no direct light.
    vec3 viewSpaceNormal = safeNormalize(v2f_viewSpaceNormal);
    float incomingIntensity = max(0.0, dot(viewSpaceNormal, viewSpaceDirToLight));
    vec3 incomingLight = incomingIntensity * lightColourAndIntensity;

    // §5: Blinn-Phong. The half vector between the directions to the eye (at the
    // view-space origin) and to the light is the normal of the facets that reflect
    // light towards the eye.
    vec3 viewSpaceDirToEye = normalize(-v2f_viewSpacePosition);
    // A light exactly opposite the eye direction leaves no half vector: then no highlight.
    vec3 halfVector = safeNormalize(viewSpaceDirToEye + viewSpaceDirToLight);
    // §6: a tighter highlight must be brighter to reflect the same energy.
    float specularNormalizationFactor = (material_specular_exponent + 2.0) / 2.0;
    float cosHalfNormal = max(0.0, dot(halfVector, viewSpaceNormal));
    // pow(0, y) is undefined for y <= 0: a facet facing away reflects nothing at any exponent.
    float specularIntensity = specularNormalizationFactor *
        (cosHalfNormal > 0.0 ? pow(cosHalfNormal, material_specular_exponent) : 0.0);
    vec3 specularMap = texture(specular_texture, v2f_texCoord).xyz;
    // §7: the angle of incidence on the facets that reflect towards the eye is the
    // angle between the direction to the light and the half vector.
    vec3 fresnelSpecular =
        specularMap * fresnelEquations(max(0.0, dot(viewSpaceDirToLight, halfVector)));

    vec3 outgoingLight =
        (incomingLight + ambientLightColourAndIntensity) * materialDiffuse +
        incomingLight * specularIntensity * fresnelSpecular;
    fragmentColor = vec4(outgoingLight, material_alpha);
}
