//! MTL → Phong material mapping.
//!
//! Our Phong model has one colour `C` and scalar coefficients, so an MTL colour triple is
//! split into a scalar strength and a normalised colour:
//! - `k_d = max(Kd)`, `C = Kd / k_d` (`C = (1,1,1)` when `k_d = 0`); so `k_d·C = Kd` exactly;
//! - `k_s = max(Ks)` (the specular tint is dropped: Phong highlights take the light's colour);
//! - `n = Ns`;
//! - `k_a = max(Ka)` (the ambient term is `k_a·C·I_a`, so a grey Ka keeps its strength);
//! - a field absent from the MTL keeps the scene default: k_a 0.1, k_d 0.6 with C white,
//!   k_s 0, n 40. `Ke`, textures, `Ni`, `d` and `illum` are ignored.

/// A Phong material read from an MTL file.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshMaterial {
    /// The MTL material name (`"default"` for the fallback).
    pub name: String,
    /// Colour C (Kd normalised by its largest channel).
    pub color: [f64; 3],
    /// k_d = max(Kd).
    pub diffuse: f64,
    /// k_s = max(Ks).
    pub specular: f64,
    /// Phong exponent n = Ns.
    pub shininess: f64,
    /// k_a = max(Ka).
    pub ambient: f64,
}

impl MeshMaterial {
    /// The fallback material: the scene defaults with a white colour.
    pub fn default_named(name: &str) -> Self {
        Self {
            name: name.to_string(),
            color: [1.0; 3],
            diffuse: 0.6,
            specular: 0.0,
            shininess: 40.0,
            ambient: 0.1,
        }
    }

    /// Maps MTL colours and exponent (each optional) as documented in this module.
    pub fn from_mtl(
        name: &str,
        kd: Option<[f64; 3]>,
        ks: Option<[f64; 3]>,
        ns: Option<f64>,
        ka: Option<[f64; 3]>,
    ) -> Self {
        let mut m = Self::default_named(name);
        let clean = |c: [f64; 3]| c.map(|x| if x.is_finite() { x.max(0.0) } else { 0.0 });
        if let Some(kd) = kd.map(clean) {
            let k = kd[0].max(kd[1]).max(kd[2]);
            m.diffuse = k;
            m.color = if k > 0.0 { kd.map(|x| x / k) } else { [1.0; 3] };
        }
        if let Some(ks) = ks.map(clean) {
            m.specular = ks[0].max(ks[1]).max(ks[2]);
        }
        if let Some(ns) = ns.filter(|n| n.is_finite() && *n >= 0.0) {
            m.shininess = ns;
        }
        if let Some(ka) = ka.map(clean) {
            m.ambient = ka[0].max(ka[1]).max(ka[2]);
        }
        m
    }
}
