//! `[[objects]]`: one match arm per object type.
//!
//! Each arm reads its keys through a [`TableReader`] (which reports unknown, missing,
//! mistyped and non-finite values at their location), then builds the shape with the
//! `scanray-trace` constructor, whose validation (radius > 0, non-zero normal, non-degenerate
//! triangle, planar polygon, min <= max) is the single source of truth; its error is placed
//! on the key it is about.
//!
//! Adding an object type is one arm in [`parse_object`] that calls a function of the form
//! `fn(&TableReader, &mut ObjectContext) -> Result<Object, SceneError>` (meshes: the file
//! `mesh_object.rs` is reserved for that loader).

use crate::error::SceneError;
use crate::reader::TableReader;
use scanray_trace::Shape;
use scanray_trace::{AxisBox, Plane, Polygon, ShapeError, Sphere, Triangle};
use scanray_trace::{Material, Object};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// The object types this build understands, for messages.
pub const OBJECT_TYPES: &[&str] = &["sphere", "plane", "triangle", "polygon", "box", "mesh"];

/// The materials defined so far: the list the renderer indexes and a name lookup.
#[derive(Debug, Clone, Default)]
pub struct Materials {
    /// Materials in definition order; `Object::material` indexes this.
    pub list: Vec<Material>,
    /// Name to index.
    pub names: HashMap<String, usize>,
}

impl Materials {
    /// Adds a named material and returns its index (a later definition of the same name
    /// replaces the lookup, which TOML's duplicate-key rule already prevents in files).
    pub fn add(&mut self, name: &str, material: Material) -> usize {
        self.list.push(material);
        let index = self.list.len() - 1;
        self.names.insert(name.to_owned(), index);
        index
    }
}

/// What an object reader may use besides its own table.
#[derive(Debug)]
pub struct ObjectContext<'a> {
    /// The folder relative paths in the scene are resolved against.
    pub base_dir: &'a Path,
    /// The scene's materials (a loader may add its own, e.g. from an MTL file).
    pub materials: &'a mut Materials,
    /// Warnings for the user, each one line `file:line:column: message`.
    pub warnings: &'a mut Vec<String>,
    /// The largest mesh (and MTL) file to read, in bytes.
    pub max_mesh_bytes: u64,
    /// Every file read besides the scene itself (meshes), so that a caller can refuse to
    /// overwrite one of them.
    pub files: &'a mut Vec<std::path::PathBuf>,
}

impl ObjectContext<'_> {
    /// Resolves the required `material = "name"` key of `t`.
    pub fn material(&self, t: &TableReader<'_>) -> Result<usize, SceneError> {
        let (name, span) = t.req_string("material")?;
        self.materials.names.get(name).copied().ok_or_else(|| {
            let mut defined: Vec<&str> = self.materials.names.keys().map(String::as_str).collect();
            defined.sort_unstable();
            let defined = if defined.is_empty() {
                "no materials are defined".to_owned()
            } else {
                format!("defined: {}", defined.join(", "))
            };
            t.error(
                &span,
                format!("material `{name}` is not defined ({defined})"),
            )
        })
    }
}

/// Reads one `[[objects]]` table.
pub fn parse_object(
    t: &TableReader<'_>,
    ctx: &mut ObjectContext<'_>,
) -> Result<Object, SceneError> {
    let (kind, kind_span) = t.req_string("type")?;
    match kind {
        "sphere" => sphere(t, ctx),
        "plane" => plane(t, ctx),
        "triangle" => triangle(t, ctx),
        "polygon" => polygon(t, ctx),
        "box" => axis_box(t, ctx),
        "mesh" => crate::mesh_object::mesh(t, ctx),
        other => Err(t.error(
            &kind_span,
            format!(
                "unknown object type `{other}` (expected one of: {})",
                OBJECT_TYPES.join(", ")
            ),
        )),
    }
}

/// Turns a constructor's error into a located one: at `key`'s value when present.
fn shape_error(t: &TableReader<'_>, key: &str, e: ShapeError) -> SceneError {
    let span = t.get(key).map_or_else(|| t.span(), |v| v.span());
    let message = match e {
        ShapeError::NonPositiveRadius => "radius must be > 0".to_owned(),
        ShapeError::ZeroNormal => "the normal is the zero vector".to_owned(),
        ShapeError::DegenerateTriangle => {
            "degenerate triangle (its vertices are collinear)".to_owned()
        }
        ShapeError::NonPlanarPolygon => {
            "non-planar polygon (a vertex is farther than 1e-6 × the diameter from its plane)"
                .to_owned()
        }
        other => other.to_string(),
    };
    t.error(&span, message)
}

fn object(shape: impl Shape + 'static, material: usize) -> Object {
    Object {
        shape: Arc::new(shape),
        material,
    }
}

fn sphere(t: &TableReader<'_>, ctx: &mut ObjectContext<'_>) -> Result<Object, SceneError> {
    t.allow(&["type", "center", "radius", "material"])?;
    let center = t.req_vec3("center")?;
    let radius = t.req_number("radius")?;
    let material = ctx.material(t)?;
    let s = Sphere::new(center, radius).map_err(|e| shape_error(t, "radius", e))?;
    Ok(object(s, material))
}

fn plane(t: &TableReader<'_>, ctx: &mut ObjectContext<'_>) -> Result<Object, SceneError> {
    t.allow(&["type", "normal", "point", "coefficients", "material"])?;
    let p = match (t.get("coefficients"), t.get("normal")) {
        (Some(c), None) => {
            if let Some(span) = t.key_span("point") {
                return Err(t.error(&span, "`point` goes with `normal`, not with `coefficients`"));
            }
            let c = crate::reader::vec4(t.source(), &format!("{}.coefficients", t.path()), c)?;
            let material = ctx.material(t)?;
            let p = Plane::from_coefficients(c).map_err(|e| shape_error(t, "coefficients", e))?;
            return Ok(object(p, material));
        }
        (Some(_), Some(_)) => {
            let span = t.key_span("coefficients").unwrap_or_else(|| t.span());
            return Err(t.error(
                &span,
                "give either `normal` and `point` or `coefficients`, not both",
            ));
        }
        (None, Some(_)) => {
            let normal = t.req_vec3("normal")?;
            let point = t.req_vec3("point")?;
            (normal, point)
        }
        (None, None) => {
            return Err(t.error(
                &t.span(),
                "missing key `normal` (with `point`) or `coefficients`",
            ));
        }
    };
    let material = ctx.material(t)?;
    let plane = Plane::from_normal_point(p.0, p.1).map_err(|e| shape_error(t, "normal", e))?;
    Ok(object(plane, material))
}

fn triangle(t: &TableReader<'_>, ctx: &mut ObjectContext<'_>) -> Result<Object, SceneError> {
    t.allow(&["type", "vertices", "material"])?;
    let v = t.req_points("vertices")?;
    if v.len() != 3 {
        let span = t.get("vertices").map_or_else(|| t.span(), |n| n.span());
        return Err(t.error(
            &span,
            format!("a triangle needs exactly 3 vertices, found {}", v.len()),
        ));
    }
    let material = ctx.material(t)?;
    let tri = Triangle::new(v[0], v[1], v[2]).map_err(|e| shape_error(t, "vertices", e))?;
    Ok(object(tri, material))
}

fn polygon(t: &TableReader<'_>, ctx: &mut ObjectContext<'_>) -> Result<Object, SceneError> {
    t.allow(&["type", "vertices", "material"])?;
    let v = t.req_points("vertices")?;
    let material = ctx.material(t)?;
    let p = Polygon::new(v).map_err(|e| shape_error(t, "vertices", e))?;
    Ok(object(p, material))
}

fn axis_box(t: &TableReader<'_>, ctx: &mut ObjectContext<'_>) -> Result<Object, SceneError> {
    t.allow(&["type", "min", "max", "material"])?;
    let min = t.req_vec3("min")?;
    let max = t.req_vec3("max")?;
    let material = ctx.material(t)?;
    let b = AxisBox::new(min, max).map_err(|e| shape_error(t, "max", e))?;
    Ok(object(b, material))
}
