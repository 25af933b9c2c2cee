//! The pure mathematics behind the `tradeoffs` tool, in f64: the Fresnel equations
//! against Schlick's approximation, the energy a normalized Blinn-Phong lobe reflects,
//! and the sRGB encode against `pow(c, 1/2.2)`. The tool prints these; the tests in
//! `xtask/tests/tradeoffs.rs` check them at known values.

/// A complex index of refraction n + ik (k = 0 for a dielectric), relative to air.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComplexIor {
    pub n: f64,
    pub k: f64,
}

/// Gold's complex index of refraction at the wavelengths of the lab's red, green and
/// blue channels: P. B. Johnson and R. W. Christy, "Optical constants of the noble
/// metals", Phys. Rev. B 6, 4370 (1972), as tabulated on refractiveindex.info
/// ("Au (Gold), Johnson and Christy 1972"), at the table's entries nearest 650, 550
/// and 450 nm (1.88, 2.26 and 2.75 eV). They have not been checked against the
/// table: check them before quoting them elsewhere.
pub const GOLD_IOR: [ComplexIor; 3] = [
    ComplexIor { n: 0.14, k: 3.697 },
    ComplexIor { n: 0.43, k: 2.455 },
    ComplexIor { n: 1.38, k: 1.914 },
];

/// The wavelengths (nm) of the table entries in [`GOLD_IOR`].
pub const GOLD_WAVELENGTHS_NM: [f64; 3] = [659.5, 548.6, 450.9];

/// A typical dielectric: glass or plastic.
pub const DIELECTRIC_IOR: ComplexIor = ComplexIor { n: 1.5, k: 0.0 };

/// Schlick's approximation, as the lab's `fresnelSchlick`.
pub fn schlick(r0: f64, cos_angle: f64) -> f64 {
    r0 + (1.0 - r0) * (1.0 - cos_angle).max(0.0).powi(5)
}

/// The reflectance seen straight on: ((n − 1)² + k²) / ((n + 1)² + k²).
pub fn normal_incidence_reflectance(ior: ComplexIor) -> f64 {
    let ComplexIor { n, k } = ior;
    ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k)
}

/// The Fresnel equations for unpolarised light from air onto a surface of index
/// `ior`, at an angle of incidence with cosine `cos_angle`: the mean of the s- and
/// p-polarised reflectances. Real arithmetic, as in PBRT's `FrConductor` (Pharr,
/// Jakob and Humphreys, *Physically Based Rendering*, 3rd ed., §8.2.1); the shader
/// variant `xtask/shaders/tradeoffs/fresnel_exact_*.glsl` computes the same formula.
pub fn fresnel_exact(cos_angle: f64, ior: ComplexIor) -> f64 {
    let cos = cos_angle.clamp(0.0, 1.0);
    let (cos2, sin2) = (cos * cos, 1.0 - cos * cos);
    let (n2, k2) = (ior.n * ior.n, ior.k * ior.k);
    let t0 = n2 - k2 - sin2;
    let a2_plus_b2 = (t0 * t0 + 4.0 * n2 * k2).sqrt();
    let t1 = a2_plus_b2 + cos2;
    let a = (0.5 * (a2_plus_b2 + t0)).max(0.0).sqrt();
    let t2 = 2.0 * cos * a;
    let rs = (t1 - t2) / (t1 + t2);
    let t3 = cos2 * a2_plus_b2 + sin2 * sin2;
    let t4 = t2 * sin2;
    let rp = rs * (t3 - t4) / (t3 + t4);
    0.5 * (rs + rp)
}

/// The same reflectance from the amplitude coefficients with complex numbers (Born and
/// Wolf's form): an independent derivation to check [`fresnel_exact`] against.
pub fn fresnel_complex(cos_angle: f64, ior: ComplexIor) -> f64 {
    let cos_i = Complex::real(cos_angle.clamp(0.0, 1.0));
    let eta = Complex::new(ior.n, ior.k);
    let sin2_i = Complex::real(1.0 - cos_angle * cos_angle);
    // Snell: sin θt = sin θi / η, so cos θt = sqrt(1 − sin²θi / η²).
    let cos_t = (Complex::real(1.0) - sin2_i.div(eta.mul(eta))).sqrt();
    let rs = (cos_i - eta.mul(cos_t)).div(cos_i + eta.mul(cos_t));
    let rp = (eta.mul(cos_i) - cos_t).div(eta.mul(cos_i) + cos_t);
    0.5 * (rs.norm2() + rp.norm2())
}

#[derive(Clone, Copy, Debug)]
struct Complex {
    re: f64,
    im: f64,
}

impl Complex {
    fn new(re: f64, im: f64) -> Complex {
        Complex { re, im }
    }
    fn real(re: f64) -> Complex {
        Complex::new(re, 0.0)
    }
    fn mul(self, o: Complex) -> Complex {
        Complex::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
    fn div(self, o: Complex) -> Complex {
        let d = o.norm2();
        Complex::new(
            (self.re * o.re + self.im * o.im) / d,
            (self.im * o.re - self.re * o.im) / d,
        )
    }
    fn norm2(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
    /// The principal square root.
    fn sqrt(self) -> Complex {
        let r = self.norm2().sqrt();
        let re = (0.5 * (r + self.re)).max(0.0).sqrt();
        let im = (0.5 * (r - self.re)).max(0.0).sqrt();
        Complex::new(re, if self.im < 0.0 { -im } else { im })
    }
}

impl std::ops::Add for Complex {
    type Output = Complex;
    fn add(self, o: Complex) -> Complex {
        Complex::new(self.re + o.re, self.im + o.im)
    }
}

impl std::ops::Sub for Complex {
    type Output = Complex;
    fn sub(self, o: Complex) -> Complex {
        Complex::new(self.re - o.re, self.im - o.im)
    }
}

/// How far one curve over the angle of incidence is from another.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurveError {
    pub max: f64,
    /// The mean over angles spaced evenly in degrees.
    pub mean: f64,
    /// Where the largest difference is.
    pub worst_angle_deg: f64,
}

/// Compares `approximate` with `exact` (both functions of the cosine of the angle) at
/// every 0.01° from 0° to 90°.
pub fn curve_error_over_angle(
    approximate: impl Fn(f64) -> f64,
    exact: impl Fn(f64) -> f64,
) -> CurveError {
    const STEPS: usize = 9000;
    let mut error = CurveError {
        max: 0.0,
        mean: 0.0,
        worst_angle_deg: 0.0,
    };
    for i in 0..=STEPS {
        let degrees = 90.0 * i as f64 / STEPS as f64;
        let cos = degrees.to_radians().cos().max(0.0);
        let difference = (approximate(cos) - exact(cos)).abs();
        error.mean += difference / (STEPS + 1) as f64;
        if difference > error.max {
            error.max = difference;
            error.worst_angle_deg = degrees;
        }
    }
    error
}

/// The factor in front of the Blinn-Phong lobe `pow(n·h, s)`, in the lab's convention:
/// the lab's BRDFs carry no 1/π (its Lambert is `incomingLight * materialDiffuse`), so
/// each factor here is π times the physical one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Normalization {
    /// Step 5: no factor.
    None,
    /// Step 6: (s + 2) / 2, the exact normalization of the half-vector distribution
    /// D(h) (∫ D(h) (n·h) dω_h = 1), applied as if it normalized the BRDF.
    Lab,
    /// (s + 8) / 8: the usual approximation of the BRDF's normalization
    /// (Akenine-Möller et al., *Real-Time Rendering*).
    Approximate,
    /// (s + 2)(s + 4) / (8 (2^(−s/2) + s)): the exact normalization of the Blinn-Phong
    /// BRDF for light at normal incidence (F. Giesen, "The Blinn-Phong normalization
    /// zoo", 2009), times π.
    Exact,
}

impl Normalization {
    pub const ALL: [Normalization; 4] = [
        Normalization::None,
        Normalization::Lab,
        Normalization::Approximate,
        Normalization::Exact,
    ];

    pub fn factor(self, s: f64) -> f64 {
        match self {
            Normalization::None => 1.0,
            Normalization::Lab => (s + 2.0) / 2.0,
            Normalization::Approximate => (s + 8.0) / 8.0,
            Normalization::Exact => (s + 2.0) * (s + 4.0) / (8.0 * ((-s / 2.0).exp2() + s)),
        }
    }

    pub fn formula(self) -> &'static str {
        match self {
            Normalization::None => "1",
            Normalization::Lab => "(s+2)/2",
            Normalization::Approximate => "(s+8)/8",
            Normalization::Exact => "(s+2)(s+4)/(8(2^(-s/2)+s))",
        }
    }
}

/// The share of the light arriving straight down the normal that the specular term
/// `factor · pow(n·h, s)` (Fresnel 1) reflects into the hemisphere, in the lab's
/// convention: (1/π) ∫ f cos θo dωo. Integrated numerically over the outgoing polar
/// angle (the lobe is symmetric about the normal, so the azimuth gives 2π), with
/// composite Simpson's rule; for normal incidence the half vector is at θo / 2.
pub fn specular_energy_at_normal_incidence(factor: f64, s: f64) -> f64 {
    const INTERVALS: usize = 8000; // even; 0.011° steps, fine for s up to 2000
    let h = std::f64::consts::FRAC_PI_2 / INTERVALS as f64;
    let integrand = |theta: f64| (theta / 2.0).cos().powf(s) * theta.cos() * theta.sin();
    let mut sum = integrand(0.0) + integrand(std::f64::consts::FRAC_PI_2);
    for i in 1..INTERVALS {
        let weight = if i % 2 == 1 { 4.0 } else { 2.0 };
        sum += weight * integrand(i as f64 * h);
    }
    let polar_integral = sum * h / 3.0;
    // (1/π) · factor · 2π · ∫ … dθ
    2.0 * factor * polar_integral
}

/// The closed form of ∫₀^{π/2} cos^s(θ/2) cos θ sin θ dθ = 4 (2^(−s/2) + s) / ((s+2)(s+4)),
/// from u = cos(θ/2), cos θ = 2u² − 1, sin θ dθ = 4u du.
pub fn blinn_phong_polar_integral(s: f64) -> f64 {
    4.0 * ((-s / 2.0).exp2() + s) / ((s + 2.0) * (s + 4.0))
}

/// The exact sRGB curves (IEC 61966-2-1), shared with the reference renderer: the
/// encode clamps to [0, 1] as a UNORM target stores it, as `GL_FRAMEBUFFER_SRGB` does.
pub use reference::sampling::{linear_to_srgb, srgb_to_linear};

/// The lab's appendix `toSrgb`: `pow(c, 1/2.2)`, clamped as a UNORM target stores it.
pub fn gamma22_encode(linear: f64) -> f64 {
    linear.clamp(0.0, 1.0).powf(1.0 / 2.2)
}

/// No encoding: the linear value stored as it is.
pub fn no_encode(linear: f64) -> f64 {
    linear.clamp(0.0, 1.0)
}

/// How far an encode is from the exact sRGB one, in 8-bit codes, over linear values
/// in [0, 1]: the largest difference, where it is, and the mean over the 256 output
/// codes (each code's linear value taken at the exact decode of that code).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EncodeError {
    pub max_codes: f64,
    pub worst_linear: f64,
    pub mean_codes_over_codes: f64,
}

pub fn encode_error(encode: impl Fn(f64) -> f64) -> EncodeError {
    let mut error = EncodeError {
        max_codes: 0.0,
        worst_linear: 0.0,
        mean_codes_over_codes: 0.0,
    };
    // Dense in the dark end, where the curves differ most.
    const STEPS: usize = 100_000;
    for i in 0..=STEPS {
        let linear = (i as f64 / STEPS as f64).powi(3);
        let difference = 255.0 * (encode(linear) - linear_to_srgb(linear)).abs();
        if difference > error.max_codes {
            error.max_codes = difference;
            error.worst_linear = linear;
        }
    }
    for code in 0..=255u8 {
        let linear = srgb_to_linear(code);
        let difference = 255.0 * (encode(linear) - linear_to_srgb(linear)).abs();
        error.mean_codes_over_codes += difference / 256.0;
    }
    error
}
