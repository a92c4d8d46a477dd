//! Ports no original routine: a reader of MATLAB's Level 5 MAT-files that trusts nothing it
//! reads.
//!
//! Not a routine of either original: SPHM writes its results with MATLAB's `save`
//! (`utilities/save_output.m`), and `sphm compare --mat` reads them. The format (MathWorks,
//! "MAT-File Format", Level 5): a 128-byte header (text, subsystem offset, version 0x0100,
//! endian indicator `IM`), then data elements, each an 8-byte tag (type, byte count; or a
//! 4-byte "small" tag with the data beside it) padded to 8 bytes. `miCOMPRESSED` elements
//! hold one zlib-compressed element; `miMATRIX` elements hold an array: flags (class),
//! dimensions, name, then for numeric classes the real part (stored in any numeric type:
//! MATLAB writes whole numbers as `miUINT8` and the like) and for structs the field names
//! and one matrix per field.
//!
//! Every count is checked against the bytes that remain before anything is allocated, a
//! compressed element is inflated to at most [`MAX_INFLATE_RATIO`] times its size and
//! [`MAX_INFLATED`] bytes, and every failure is an error saying where it is: a damaged,
//! truncated or foreign file gives an error, never a panic or an abort.
//!
//! Input: the bytes of a file. Output: its numeric matrices (as f64, column-major) and the
//! field names and numeric fields of its structs.

use anyhow::{anyhow, bail, Context, Result};
use std::collections::BTreeMap;
use std::io::Read;

/// Length of the header.
const HEADER: usize = 128;
/// Data types of the tags (MAT-File Format, Table 1-1).
const MI_INT8: u32 = 1;
const MI_UINT8: u32 = 2;
const MI_INT16: u32 = 3;
const MI_UINT16: u32 = 4;
const MI_INT32: u32 = 5;
const MI_UINT32: u32 = 6;
const MI_SINGLE: u32 = 7;
const MI_DOUBLE: u32 = 9;
const MI_INT64: u32 = 12;
const MI_UINT64: u32 = 13;
const MI_MATRIX: u32 = 14;
const MI_COMPRESSED: u32 = 15;
/// Array classes (Table 1-3).
const MX_STRUCT: u8 = 2;
const MX_DOUBLE: u8 = 6;
const MX_SINGLE: u8 = 7;
const MX_INT8: u8 = 8;
const MX_UINT64: u8 = 15;
/// The complex flag of the array flags.
const COMPLEX_FLAG: u32 = 0x0800;
/// zlib's largest ratio of output to input is about 1032: a larger claim is damage.
pub const MAX_INFLATE_RATIO: usize = 1100;
/// At most this many bytes from one compressed element (1 GiB).
pub const MAX_INFLATED: usize = 1 << 30;
/// Nesting of structs within structs this reader follows at most.
const MAX_DEPTH: usize = 8;

/// A variable of a MAT-file.
#[derive(Clone, Debug, PartialEq)]
pub enum MatValue {
    /// A numeric array: its dimensions and values (column-major), as f64.
    Numeric { dims: Vec<usize>, values: Vec<f64> },
    /// A struct (1 x 1): its fields in the file's order.
    Struct(Vec<(String, MatValue)>),
    /// Anything else (strings, cells, sparse, objects): not read.
    Other,
}

impl MatValue {
    /// The single number of a 1 x 1 numeric array.
    pub fn scalar(&self) -> Option<f64> {
        match self {
            MatValue::Numeric { values, .. } if values.len() == 1 => Some(values[0]),
            _ => None,
        }
    }
}

/// Read every top-level variable of a MAT-file's bytes.
pub fn read_mat(bytes: &[u8]) -> Result<BTreeMap<String, MatValue>> {
    if bytes.len() < HEADER {
        bail!(
            "it has {} bytes, fewer than the {HEADER} of a MAT-file header",
            bytes.len()
        );
    }
    if !bytes.starts_with(b"MATLAB 5.0 MAT-file") {
        bail!("it is not a MATLAB 5.0 MAT-file (its header does not say so)");
    }
    match &bytes[126..128] {
        b"IM" => {}
        b"MI" => bail!("it is written big-endian, which this reader does not read"),
        _ => bail!("its header has no endian indicator (bytes 126-127)"),
    }
    let mut vars = BTreeMap::new();
    let mut r = Cursor::new(&bytes[HEADER..], HEADER);
    while !r.is_empty() {
        let (ty, data) = r.element().context("a top-level element")?;
        let (name, value) = match ty {
            MI_MATRIX => matrix(data, 0)?,
            MI_COMPRESSED => {
                let inflated = inflate(data.bytes)
                    .with_context(|| format!("the compressed element at byte {}", data.offset))?;
                let mut inner = Cursor::new(&inflated, 0);
                let (ty, data) = inner.element().context("inside a compressed element")?;
                if ty != MI_MATRIX {
                    continue;
                }
                matrix(data, 0)?
            }
            _ => continue,
        };
        vars.insert(name, value);
    }
    Ok(vars)
}

/// zlib-inflate `data`, to at most [`MAX_INFLATE_RATIO`] times its size.
fn inflate(data: &[u8]) -> Result<Vec<u8>> {
    let limit = data
        .len()
        .saturating_mul(MAX_INFLATE_RATIO)
        .min(MAX_INFLATED);
    let mut out = Vec::new();
    flate2::read::ZlibDecoder::new(data)
        .take(limit as u64 + 1)
        .read_to_end(&mut out)
        .map_err(|e| anyhow!("it does not inflate: {e}"))?;
    if out.len() > limit {
        bail!("it inflates to more than {limit} bytes");
    }
    Ok(out)
}

/// The bytes of one element and where they start in the file.
#[derive(Clone, Copy)]
struct Element<'a> {
    bytes: &'a [u8],
    offset: usize,
}

/// A position in a byte slice; `base` is the slice's offset in the file (for messages).
struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
    base: usize,
}

impl<'a> Cursor<'a> {
    fn new(bytes: &'a [u8], base: usize) -> Self {
        Cursor { bytes, at: 0, base }
    }

    fn is_empty(&self) -> bool {
        self.at >= self.bytes.len()
    }

    fn u32(&mut self) -> Result<u32> {
        let b = self
            .bytes
            .get(self.at..self.at + 4)
            .ok_or_else(|| anyhow!("the file ends inside a tag at byte {}", self.base + self.at))?;
        self.at += 4;
        Ok(u32::from_le_bytes(b.try_into().expect("4 bytes")))
    }

    /// The next element: its data type and its data, the cursor moved past its padding.
    fn element(&mut self) -> Result<(u32, Element<'a>)> {
        let start = self.at;
        let first = self.u32()?;
        let (ty, n, small) = if first >> 16 != 0 {
            (first & 0xFFFF, (first >> 16) as usize, true)
        } else {
            (first, self.u32()? as usize, false)
        };
        let data_at = self.at;
        let room = self.bytes.len() - data_at;
        if small && n > 4 {
            bail!(
                "the small element at byte {} claims {n} bytes (at most 4)",
                self.base + start
            );
        }
        if n > room && !small {
            bail!(
                "the element at byte {} claims {n} bytes, {room} remain",
                self.base + start
            );
        }
        let data = if small {
            let end = (data_at + 4).min(self.bytes.len());
            self.at = end;
            &self.bytes[data_at..(data_at + n).min(end)]
        } else {
            // Elements are padded to 8 bytes (compressed ones are not).
            let padded = if ty == MI_COMPRESSED {
                n
            } else {
                n.div_ceil(8) * 8
            };
            self.at = (data_at + padded).min(self.bytes.len());
            &self.bytes[data_at..data_at + n]
        };
        Ok((
            ty,
            Element {
                bytes: data,
                offset: self.base + data_at,
            },
        ))
    }
}

/// The numbers of a numeric element as f64.
fn numbers(ty: u32, e: Element) -> Result<Vec<f64>> {
    let b = e.bytes;
    let conv = |size: usize, f: &dyn Fn(&[u8]) -> f64| -> Result<Vec<f64>> {
        if !b.len().is_multiple_of(size) {
            bail!(
                "the numbers at byte {} are {} bytes, not a multiple of {size}",
                e.offset,
                b.len()
            );
        }
        Ok(b.chunks_exact(size).map(f).collect())
    };
    match ty {
        MI_DOUBLE => conv(8, &|c| f64::from_le_bytes(c.try_into().expect("8"))),
        MI_SINGLE => conv(4, &|c| f32::from_le_bytes(c.try_into().expect("4")) as f64),
        MI_INT8 => conv(1, &|c| c[0] as i8 as f64),
        MI_UINT8 => conv(1, &|c| c[0] as f64),
        MI_INT16 => conv(2, &|c| i16::from_le_bytes(c.try_into().expect("2")) as f64),
        MI_UINT16 => conv(2, &|c| u16::from_le_bytes(c.try_into().expect("2")) as f64),
        MI_INT32 => conv(4, &|c| i32::from_le_bytes(c.try_into().expect("4")) as f64),
        MI_UINT32 => conv(4, &|c| u32::from_le_bytes(c.try_into().expect("4")) as f64),
        MI_INT64 => conv(8, &|c| i64::from_le_bytes(c.try_into().expect("8")) as f64),
        MI_UINT64 => conv(8, &|c| u64::from_le_bytes(c.try_into().expect("8")) as f64),
        other => bail!(
            "the element at byte {} has type {other}, not a number",
            e.offset
        ),
    }
}

/// An miMATRIX element: (name, value).
fn matrix(e: Element, depth: usize) -> Result<(String, MatValue)> {
    if depth > MAX_DEPTH {
        bail!(
            "structs nested deeper than {MAX_DEPTH} at byte {}",
            e.offset
        );
    }
    let mut r = Cursor::new(e.bytes, e.offset);
    let (_, flags) = r.element().context("the array flags")?;
    if flags.bytes.len() < 8 {
        bail!("the array flags at byte {} are short", flags.offset);
    }
    let flag_word = u32::from_le_bytes(flags.bytes[..4].try_into().expect("4"));
    let class = (flag_word & 0xFF) as u8;
    let (dty, dims) = r.element().context("the dimensions")?;
    let dims: Vec<usize> = numbers(dty, dims)?
        .into_iter()
        .map(|d| if d >= 0.0 { d as usize } else { usize::MAX })
        .collect();
    let count = dims
        .iter()
        .try_fold(1usize, |n, &d| n.checked_mul(d))
        .ok_or_else(|| anyhow!("the dimensions {dims:?} at byte {} overflow", e.offset))?;
    let (_, name) = r.element().context("the array name")?;
    let name = String::from_utf8_lossy(name.bytes).into_owned();
    let value = match class {
        MX_DOUBLE | MX_SINGLE | MX_INT8..=MX_UINT64 => {
            if flag_word & COMPLEX_FLAG != 0 {
                MatValue::Other
            } else {
                let (ty, re) = r
                    .element()
                    .with_context(|| format!("the values of {name}"))?;
                let values = numbers(ty, re)?;
                if values.len() != count {
                    bail!(
                        "{name} has {} values, its dimensions {dims:?} need {count}",
                        values.len()
                    );
                }
                MatValue::Numeric { dims, values }
            }
        }
        MX_STRUCT => {
            let (ty, len) = r.element().context("the field name length")?;
            let len = numbers(ty, len)?.first().copied().unwrap_or(0.0);
            if !(1.0..=4096.0).contains(&len) {
                bail!("the struct {name} has field names of length {len}");
            }
            let (_, names) = r.element().context("the field names")?;
            let fields: Vec<String> = names
                .bytes
                .chunks(len as usize)
                .map(|c| {
                    let end = c.iter().position(|&b| b == 0).unwrap_or(c.len());
                    String::from_utf8_lossy(&c[..end]).into_owned()
                })
                .collect();
            if count != 1 {
                // Struct arrays: the field names are kept, their values are not read.
                MatValue::Struct(fields.into_iter().map(|f| (f, MatValue::Other)).collect())
            } else {
                let mut out = Vec::new();
                for field in fields {
                    let (ty, sub) = r
                        .element()
                        .with_context(|| format!("the field {field} of {name}"))?;
                    let value = if ty == MI_MATRIX && !sub.bytes.is_empty() {
                        matrix(sub, depth + 1)?.1
                    } else {
                        MatValue::Other
                    };
                    out.push((field, value));
                }
                MatValue::Struct(out)
            }
        }
        _ => MatValue::Other,
    };
    Ok((name, value))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A MAT-file header and the bytes of one uncompressed double matrix.
    fn file_with_matrix(name: &str, rows: u32, values: &[f64]) -> Vec<u8> {
        let mut f = b"MATLAB 5.0 MAT-file, test".to_vec();
        f.resize(124, b' ');
        f.extend_from_slice(&[0, 1]);
        f.extend_from_slice(b"IM");
        let mut m = Vec::new();
        let mut put = |ty: u32, data: &[u8]| {
            m.extend_from_slice(&ty.to_le_bytes());
            m.extend_from_slice(&(data.len() as u32).to_le_bytes());
            m.extend_from_slice(data);
            while m.len() % 8 != 0 {
                m.push(0);
            }
        };
        put(MI_UINT32, &[6, 0, 0, 0, 0, 0, 0, 0]);
        let cols = values.len() as u32 / rows;
        put(MI_INT32, &[rows.to_le_bytes(), cols.to_le_bytes()].concat());
        put(MI_INT8, name.as_bytes());
        let v: Vec<u8> = values.iter().flat_map(|x| x.to_le_bytes()).collect();
        put(MI_DOUBLE, &v);
        f.extend_from_slice(&MI_MATRIX.to_le_bytes());
        f.extend_from_slice(&(m.len() as u32).to_le_bytes());
        f.extend(m);
        f
    }

    #[test]
    fn reads_a_matrix_and_refuses_damage_without_panicking() {
        let f = file_with_matrix("t_hist", 3, &[1.0, 2.0, 3.0]);
        let vars = read_mat(&f).unwrap();
        assert_eq!(
            vars["t_hist"],
            MatValue::Numeric {
                dims: vec![3, 1],
                values: vec![1.0, 2.0, 3.0]
            }
        );
        // Every truncation and every single-bit flip: an error or a value, never a panic.
        for n in 0..f.len() {
            let _ = read_mat(&f[..n]);
        }
        for byte in 0..f.len() {
            for bit in 0..8 {
                let mut g = f.clone();
                g[byte] ^= 1 << bit;
                let _ = read_mat(&g);
            }
        }
        assert!(read_mat(b"").is_err());
        assert!(read_mat(&[b'x'; 200]).is_err());
    }
}
