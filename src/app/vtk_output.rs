//! Ports no original routine: ParaView output: one VTK XML unstructured-grid file per saved
//! step and a `.pvd` collection of them with their times.
//!
//! Neither original writes VTK (SPHM plots with MATLAB, `plot_particle_evolution.m`;
//! Liu & Liu write text, `output.f`); this is the viewer's counterpart of both. No paper
//! equation.
//!
//! Input: the particles after a step (real and virtual). Output: `step_NNNNN.vtu`, every
//! particle a VTK vertex at (x, y, z) (missing coordinates 0), with point data
//! `velocity` (3 components), `density`, `pressure`, `energy`, `smoothing_length`,
//! `mass`, `part_type` (SPHM's `geom.part_type`: 1 gas, 2 water, negative = virtual) and
//! `is_virtual` (1 for the boundary particles, 0 for the real ones) and `body` (k for
//! the particles of floating body k, 1-based; 0 for the others), all doubles
//! stored exactly (base64 binary, VTK's XML format 1.0 with UInt64 headers). `run.pvd`
//! lists the files with their times; ParaView opens it and plays the run.

use crate::app::output_format::fmt_f64;
use crate::particles::Particles;
use anyhow::Result;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// The collection file of a run directory.
pub const PVD_FILE: &str = "run.pvd";

/// VTK's 3 coordinates per point.
const VTK_COMPONENTS: usize = 3;

/// VTK's cell type of a single point (`VTK_VERTEX`).
const VTK_VERTEX: u8 = 1;

/// Path of the VTK file of step `its`.
pub fn vtu_path(dir: &Path, its: usize) -> PathBuf {
    dir.join(vtu_name(its))
}

/// File name of the VTK file of step `its`.
pub fn vtu_name(its: usize) -> String {
    format!("step_{its:05}.vtu")
}

/// Rows of D numbers as VTK's 3 per point, with zeros for the missing axes.
fn padded<const D: usize>(a: &[[f64; D]]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() * VTK_COMPONENTS];
    for (i, row) in a.iter().enumerate() {
        out[i * VTK_COMPONENTS..i * VTK_COMPONENTS + D].copy_from_slice(row);
    }
    out
}

/// A VTK XML data array in `format="binary"`: base64 of a UInt64 byte count followed by
/// the little-endian values.
fn data_array(
    out: &mut String,
    vtk_type: &str,
    name: Option<&str>,
    components: usize,
    bytes: &[u8],
) {
    let name = name.map(|n| format!(" Name=\"{n}\"")).unwrap_or_default();
    let mut block = (bytes.len() as u64).to_le_bytes().to_vec();
    block.extend_from_slice(bytes);
    let _ = write!(
        out,
        "<DataArray type=\"{vtk_type}\"{name} format=\"binary\" \
         NumberOfComponents=\"{components}\">{}</DataArray>",
        base64(&block)
    );
}

fn f64_bytes(v: &[f64]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// Standard base64 (RFC 4648, with padding).
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// The VTK XML (`.vtu`) text of all particles of `p` (the step's time goes to the
/// `.pvd` collection).
pub fn step_vtu<const D: usize>(p: &Particles<D>) -> Result<Vec<u8>> {
    let tnp = p.tnp();
    let mut s = format!(
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" \
         header_type=\"UInt64\"><UnstructuredGrid><Piece NumberOfPoints=\"{tnp}\" \
         NumberOfCells=\"{tnp}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" \
         NumberOfPolys=\"0\" NumberOfVerts=\"0\"><PointData Scalars=\"density\" \
         Vectors=\"velocity\">"
    );
    data_array(
        &mut s,
        "Float64",
        Some("velocity"),
        3,
        &f64_bytes(&padded(&p.v)),
    );
    for (name, values) in [
        ("density", &p.rho),
        ("pressure", &p.p),
        ("energy", &p.e),
        ("smoothing_length", &p.hsml),
        ("mass", &p.mass),
    ] {
        data_array(&mut s, "Float64", Some(name), 1, &f64_bytes(values));
    }
    let part_type: Vec<u8> = p.part_type.iter().flat_map(|t| t.to_le_bytes()).collect();
    data_array(&mut s, "Int32", Some("part_type"), 1, &part_type);
    let is_virtual: Vec<u8> = (0..tnp).map(|i| u8::from(i >= p.nrp)).collect();
    data_array(&mut s, "UInt8", Some("is_virtual"), 1, &is_virtual);
    // Floating bodies: k + 1 on body k's particles, 0 elsewhere.
    let body: Vec<u8> = p
        .part_type
        .iter()
        .flat_map(|&t| {
            let k = crate::paper::rigid_body::body_of(t).map_or(0, |k| k as u32 + 1);
            k.to_le_bytes()
        })
        .collect();
    data_array(&mut s, "UInt32", Some("body"), 1, &body);
    s.push_str("</PointData><CellData/><Points>");
    data_array(&mut s, "Float64", None, 3, &f64_bytes(&padded(&p.x)));
    s.push_str("</Points><Cells>");
    let counts = |from: u64| -> Vec<u8> {
        (from..from + tnp as u64)
            .flat_map(|k| k.to_le_bytes())
            .collect()
    };
    data_array(&mut s, "UInt64", Some("connectivity"), 1, &counts(0));
    data_array(&mut s, "UInt64", Some("offsets"), 1, &counts(1));
    data_array(&mut s, "UInt8", Some("types"), 1, &vec![VTK_VERTEX; tnp]);
    s.push_str("</Cells></Piece></UnstructuredGrid></VTKFile>");
    Ok(s.into_bytes())
}

/// The `.pvd` collection text of `(time, file name)` entries.
pub fn pvd_text(entries: &[(f64, String)]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n\
         <VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, file) in entries {
        s.push_str(&format!(
            "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{file}\"/>\n",
            fmt_f64(*t)
        ));
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    s
}
