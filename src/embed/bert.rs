//! A BERT encoder (as in Hugging Face `BertModel`, inference only) on nalgebra, f32,
//! with sentence-transformers mean pooling.
//!
//! Activations are `hidden × tokens` matrices, one column per token. Several texts are
//! packed side by side: the dense layers see every token of the batch at once, and
//! attention runs per text on its own columns — the same result as padding to a common
//! length with an attention mask (masked keys get weight exactly 0 there), without the
//! padding work.

use super::error::EmbedError;
use nalgebra::{DMatrix, DMatrixView, DVector};
use safetensors::{Dtype, SafeTensors};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Refuse weights files larger than this (a foreign or damaged file is not read whole).
pub const MAX_WEIGHTS_BYTES: u64 = 2 << 30;

/// The sizes of the encoder, from `config.json`.
#[derive(Debug, Clone, PartialEq)]
pub struct BertConfig {
    pub vocab_size: usize,
    pub hidden_size: usize,
    pub num_hidden_layers: usize,
    pub num_attention_heads: usize,
    pub intermediate_size: usize,
    pub max_position_embeddings: usize,
    pub type_vocab_size: usize,
    pub layer_norm_eps: f32,
}

impl BertConfig {
    /// Parse `config.json` text; `file` names it in errors.
    pub fn from_json(text: &str, file: &Path) -> Result<Self, EmbedError> {
        let bad = |d: String| EmbedError::bad_file(file, d);
        let v: Value =
            serde_json::from_str(text).map_err(|e| bad(format!("not valid JSON ({e})")))?;
        if let Some(t) = v.get("model_type").and_then(Value::as_str)
            && t != "bert"
        {
            return Err(bad(format!("model_type is {t:?}, not \"bert\"")));
        }
        let act = v
            .get("hidden_act")
            .and_then(Value::as_str)
            .unwrap_or("gelu");
        if act != "gelu" {
            return Err(bad(format!(
                "hidden_act {act:?} is not supported (whereto implements BERT's exact \"gelu\")"
            )));
        }
        if let Some(p) = v.get("position_embedding_type").and_then(Value::as_str)
            && p != "absolute"
        {
            return Err(bad(format!(
                "position_embedding_type {p:?} is not supported"
            )));
        }
        let size = |k: &str, max: usize| -> Result<usize, EmbedError> {
            let n = v
                .get(k)
                .and_then(Value::as_u64)
                .ok_or_else(|| bad(format!("{k} is missing or not a whole number")))?;
            if n == 0 || n > max as u64 {
                return Err(bad(format!("{k} = {n} is out of range (1..={max})")));
            }
            Ok(n as usize)
        };
        let cfg = BertConfig {
            vocab_size: size("vocab_size", 1 << 20)?,
            hidden_size: size("hidden_size", 1 << 14)?,
            num_hidden_layers: size("num_hidden_layers", 256)?,
            num_attention_heads: size("num_attention_heads", 1024)?,
            intermediate_size: size("intermediate_size", 1 << 16)?,
            max_position_embeddings: size("max_position_embeddings", 1 << 16)?,
            type_vocab_size: size("type_vocab_size", 1 << 10)?,
            layer_norm_eps: v
                .get("layer_norm_eps")
                .and_then(Value::as_f64)
                .unwrap_or(1e-12) as f32,
        };
        if !cfg.hidden_size.is_multiple_of(cfg.num_attention_heads) {
            return Err(bad(format!(
                "hidden_size {} is not a multiple of num_attention_heads {}",
                cfg.hidden_size, cfg.num_attention_heads
            )));
        }
        if !(cfg.layer_norm_eps.is_finite() && cfg.layer_norm_eps > 0.0) {
            return Err(bad("layer_norm_eps must be a positive number".into()));
        }
        Ok(cfg)
    }
}

/// Inputs with at most this many tokens use [`few_columns`]; more use matrixmultiply.
/// At least 5 (see [`Linear::apply`]).
const FEW_COLUMNS: usize = 16;
const _: () = assert!(FEW_COLUMNS >= 5);

/// `y = W x + b`, with `W` (`out × inp`) kept row-major as in the file (a PyTorch
/// `Linear` weight).
#[derive(Debug, Clone)]
struct Linear {
    w: Vec<f32>,
    out: usize,
    inp: usize,
    b: DVector<f32>,
}

impl Linear {
    fn apply(&self, x: &DMatrix<f32>) -> DMatrix<f32> {
        // nalgebra sends a product to matrixmultiply only when every dimension exceeds
        // 5; below that it loops over axpy, which on a strided view runs past the end of
        // its slices (nalgebra 0.35.0, dimforge/nalgebra#1616: undefined behaviour, a
        // segfault here in release). So the strided view goes only where matrixmultiply
        // takes it.
        let mut y = if x.ncols() <= FEW_COLUMNS || self.out <= 5 || self.inp <= 5 {
            few_columns(&self.w, self.out, self.inp, x)
        } else {
            // The row-major weights as a strided view (row stride `inp`, column stride 1):
            // nalgebra hands the product to matrixmultiply's blocked SIMD gemm.
            let w = DMatrixView::from_slice_with_strides(&self.w, self.out, self.inp, self.inp, 1);
            w * x
        };
        for mut col in y.column_iter_mut() {
            col += &self.b;
        }
        y
    }
}

/// `W x` for a few columns `x`, reading each weight once: a gemm would first copy
/// ("pack") the whole weight matrix, which for a short text (a name is 3–5 tokens) costs
/// more than the arithmetic. AVX2/FMA tiles where the CPU has them ([`super::kernel`]),
/// else portable dot products.
fn few_columns(w: &[f32], out: usize, inp: usize, x: &DMatrix<f32>) -> DMatrix<f32> {
    let n = x.ncols();
    if let Some(y) = super::kernel::matmul(w, out, inp, x.as_slice(), n) {
        return DMatrix::from_vec(out, n, y);
    }
    few_columns_portable(w, out, inp, x)
}

fn few_columns_portable(w: &[f32], out: usize, inp: usize, x: &DMatrix<f32>) -> DMatrix<f32> {
    let n = x.ncols();
    let xs = x.as_slice();
    let mut y = DMatrix::<f32>::zeros(out, n);
    for (o, row) in w.chunks_exact(inp).take(out).enumerate() {
        for (t, col) in xs.chunks_exact(inp).take(n).enumerate() {
            y[(o, t)] = dot(row, col);
        }
    }
    y
}

/// A dot product with 16 independent partial sums (vectorisable), summed in a fixed
/// order.
fn dot(a: &[f32], b: &[f32]) -> f32 {
    const L: usize = 16;
    let mut acc = [0.0f32; L];
    let (ca, cb) = (a.chunks_exact(L), b.chunks_exact(L));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for i in 0..L {
            acc[i] += x[i] * y[i];
        }
    }
    let mut s = 0.0f32;
    for v in acc {
        s += v;
    }
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

#[derive(Debug, Clone)]
struct LayerNorm {
    gamma: DVector<f32>,
    beta: DVector<f32>,
    eps: f32,
}

impl LayerNorm {
    /// Normalise every column in place.
    fn apply(&self, x: &mut DMatrix<f32>) {
        let n = x.nrows() as f64;
        for mut col in x.column_iter_mut() {
            let mean = col.iter().map(|&v| v as f64).sum::<f64>() / n;
            let var = col.iter().map(|&v| (v as f64 - mean).powi(2)).sum::<f64>() / n;
            let inv = 1.0 / (var + self.eps as f64).sqrt();
            for ((v, g), b) in col.iter_mut().zip(self.gamma.iter()).zip(self.beta.iter()) {
                *v = ((*v as f64 - mean) * inv) as f32 * g + b;
            }
        }
    }
}

#[derive(Debug, Clone)]
struct Layer {
    query: Linear,
    key: Linear,
    value: Linear,
    attention_out: Linear,
    attention_norm: LayerNorm,
    intermediate: Linear,
    output: Linear,
    output_norm: LayerNorm,
}

/// The encoder's weights.
#[derive(Debug, Clone)]
pub struct Bert {
    config: BertConfig,
    /// `hidden × vocab`: column `id` is the embedding of token `id`.
    word: DMatrix<f32>,
    /// `hidden × max_position`.
    position: DMatrix<f32>,
    token_type0: DVector<f32>,
    embedding_norm: LayerNorm,
    layers: Vec<Layer>,
}

/// Reads and checks the tensors of one safetensors file.
struct Tensors<'a> {
    st: SafeTensors<'a>,
    file: PathBuf,
    prefix: &'static str,
}

impl Tensors<'_> {
    fn get(&self, name: &str, shape: &[usize]) -> Result<Vec<f32>, EmbedError> {
        let full = format!("{}{name}", self.prefix);
        let err = |detail: String| EmbedError::Tensor {
            file: self.file.clone(),
            tensor: full.clone(),
            detail,
        };
        let view = self
            .st
            .tensor(&full)
            .map_err(|_| err("missing (is this a BERT model such as all-MiniLM-L6-v2?)".into()))?;
        if view.dtype() != Dtype::F32 {
            return Err(err(format!("dtype {:?}, expected F32", view.dtype())));
        }
        if view.shape() != shape {
            return Err(err(format!(
                "shape {:?}, expected {:?} (from config.json)",
                view.shape(),
                shape
            )));
        }
        let data = view.data();
        if data.len() != shape.iter().product::<usize>() * 4 {
            return Err(err(format!("{} bytes do not fit its shape", data.len())));
        }
        let v: Vec<f32> = data
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect();
        if v.iter().any(|x| !x.is_finite()) {
            return Err(err("contains NaN or infinity".into()));
        }
        Ok(v)
    }

    fn vector(&self, name: &str, n: usize) -> Result<DVector<f32>, EmbedError> {
        Ok(DVector::from_vec(self.get(name, &[n])?))
    }

    /// A `[rows, cols]` row-major tensor whose rows are vectors: `cols × rows`, one
    /// column per row (no copy).
    fn columns(&self, name: &str, rows: usize, cols: usize) -> Result<DMatrix<f32>, EmbedError> {
        Ok(DMatrix::from_vec(
            cols,
            rows,
            self.get(name, &[rows, cols])?,
        ))
    }

    fn linear(&self, name: &str, out: usize, inp: usize) -> Result<Linear, EmbedError> {
        Ok(Linear {
            w: self.get(&format!("{name}.weight"), &[out, inp])?,
            out,
            inp,
            b: self.vector(&format!("{name}.bias"), out)?,
        })
    }

    fn norm(&self, name: &str, n: usize, eps: f32) -> Result<LayerNorm, EmbedError> {
        Ok(LayerNorm {
            gamma: self.vector(&format!("{name}.weight"), n)?,
            beta: self.vector(&format!("{name}.bias"), n)?,
            eps,
        })
    }
}

impl Bert {
    /// Load the weights of `file` (safetensors) for `config`. Tensor names may carry a
    /// `bert.` prefix (checkpoints of `BertFor…` heads) or not (`BertModel`).
    pub fn load(config: BertConfig, file: &Path) -> Result<Self, EmbedError> {
        let meta = std::fs::metadata(file).map_err(|e| EmbedError::io(file, e))?;
        if meta.len() > MAX_WEIGHTS_BYTES {
            return Err(EmbedError::bad_file(
                file,
                format!(
                    "{} bytes is too large for a sentence-embedding model",
                    meta.len()
                ),
            ));
        }
        let bytes = std::fs::read(file).map_err(|e| EmbedError::io(file, e))?;
        let st = SafeTensors::deserialize(&bytes).map_err(|e| {
            EmbedError::bad_file(file, format!("not a valid safetensors file ({e})"))
        })?;
        let prefix = if st.tensor("embeddings.word_embeddings.weight").is_ok() {
            ""
        } else {
            "bert."
        };
        let t = Tensors {
            st,
            file: file.to_path_buf(),
            prefix,
        };
        let c = &config;
        let (h, i, eps) = (c.hidden_size, c.intermediate_size, c.layer_norm_eps);
        let word = t.columns("embeddings.word_embeddings.weight", c.vocab_size, h)?;
        let position = t.columns(
            "embeddings.position_embeddings.weight",
            c.max_position_embeddings,
            h,
        )?;
        let types = t.columns(
            "embeddings.token_type_embeddings.weight",
            c.type_vocab_size,
            h,
        )?;
        let token_type0 = types.column(0).into_owned();
        let embedding_norm = t.norm("embeddings.LayerNorm", h, eps)?;
        let mut layers = Vec::with_capacity(c.num_hidden_layers);
        for l in 0..c.num_hidden_layers {
            let p = format!("encoder.layer.{l}");
            layers.push(Layer {
                query: t.linear(&format!("{p}.attention.self.query"), h, h)?,
                key: t.linear(&format!("{p}.attention.self.key"), h, h)?,
                value: t.linear(&format!("{p}.attention.self.value"), h, h)?,
                attention_out: t.linear(&format!("{p}.attention.output.dense"), h, h)?,
                attention_norm: t.norm(&format!("{p}.attention.output.LayerNorm"), h, eps)?,
                intermediate: t.linear(&format!("{p}.intermediate.dense"), i, h)?,
                output: t.linear(&format!("{p}.output.dense"), h, i)?,
                output_norm: t.norm(&format!("{p}.output.LayerNorm"), h, eps)?,
            });
        }
        Ok(Bert {
            config,
            word,
            position,
            token_type0,
            embedding_norm,
            layers,
        })
    }

    pub fn config(&self) -> &BertConfig {
        &self.config
    }

    /// Mean-pooled last hidden states (not yet normalised) of each token sequence. Every
    /// id must be below `vocab_size` and every sequence at most `max_position_embeddings`
    /// long (the caller guarantees both; anything else is clamped, never a panic).
    pub fn pooled(&self, seqs: &[Vec<u32>]) -> Vec<Vec<f32>> {
        let hsize = self.config.hidden_size;
        let max_pos = self.config.max_position_embeddings;
        let vocab = self.config.vocab_size;
        let seqs: Vec<&[u32]> = seqs.iter().map(|s| &s[..s.len().min(max_pos)]).collect();
        let total: usize = seqs.iter().map(|s| s.len()).sum();
        if total == 0 {
            return seqs.iter().map(|_| vec![0.0; hsize]).collect();
        }
        let mut ranges = Vec::with_capacity(seqs.len());
        let mut h = DMatrix::<f32>::zeros(hsize, total);
        let mut col = 0;
        for s in &seqs {
            ranges.push((col, s.len()));
            for (pos, &id) in s.iter().enumerate() {
                let id = (id as usize).min(vocab - 1);
                let mut c = h.column_mut(col);
                c.copy_from(&self.word.column(id));
                c += self.position.column(pos);
                c += &self.token_type0;
                col += 1;
            }
        }
        self.embedding_norm.apply(&mut h);
        for layer in &self.layers {
            h = self.layer(layer, h, &ranges);
        }
        ranges
            .iter()
            .map(|&(start, len)| {
                if len == 0 {
                    return vec![0.0; hsize];
                }
                let mut sum = DVector::<f32>::zeros(hsize);
                for j in start..start + len {
                    sum += h.column(j);
                }
                sum.iter().map(|v| v / len as f32).collect()
            })
            .collect()
    }

    fn layer(&self, l: &Layer, h: DMatrix<f32>, ranges: &[(usize, usize)]) -> DMatrix<f32> {
        let heads = self.config.num_attention_heads;
        let d = self.config.hidden_size / heads;
        let scale = 1.0 / (d as f32).sqrt();
        let q = l.query.apply(&h);
        let k = l.key.apply(&h);
        let v = l.value.apply(&h);
        let mut context = DMatrix::<f32>::zeros(h.nrows(), h.ncols());
        for &(start, len) in ranges {
            if len == 0 {
                continue;
            }
            for head in 0..heads {
                let r = head * d;
                let qh = q.view((r, start), (d, len));
                let kh = k.view((r, start), (d, len));
                let vh = v.view((r, start), (d, len));
                // scores[k, q] = key k · query q; softmax over keys (each column).
                let mut scores = kh.tr_mul(&qh);
                for mut c in scores.column_iter_mut() {
                    let max = c.iter().fold(f32::NEG_INFINITY, |m, &x| m.max(x * scale));
                    let mut sum = 0.0;
                    for x in c.iter_mut() {
                        *x = (*x * scale - max).exp();
                        sum += *x;
                    }
                    c /= sum;
                }
                context
                    .view_mut((r, start), (d, len))
                    .copy_from(&(vh * scores));
            }
        }
        let mut a = l.attention_out.apply(&context);
        a += &h;
        l.attention_norm.apply(&mut a);
        let mut inter = l.intermediate.apply(&a);
        inter.apply(|x| *x = gelu(*x));
        let mut out = l.output.apply(&inter);
        out += &a;
        l.output_norm.apply(&mut out);
        out
    }
}

/// BERT's exact GELU, `x · Φ(x) = x/2 · (1 + erf(x/√2))`.
pub fn gelu(x: f32) -> f32 {
    let x = x as f64;
    (0.5 * x * (1.0 + erf(x / std::f64::consts::SQRT_2))) as f32
}

/// erf with a relative error below 1.2e-7 everywhere (the Chebyshev fit of *Numerical
/// Recipes*, §6.2), far inside f32 accuracy of the activations.
pub fn erf(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let erfc = t * poly.exp();
    if x >= 0.0 { 1.0 - erfc } else { erfc - 1.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erf_matches_known_values() {
        for (x, e) in [
            (0.0, 0.0),
            (0.5, 0.520_499_877_813_046_5),
            (1.0, 0.842_700_792_949_714_9),
            (-1.0, -0.842_700_792_949_714_9),
            (2.0, 0.995_322_265_018_952_7),
            (3.5, 0.999_999_256_901_627_7),
        ] {
            assert!((erf(x) - e).abs() < 2e-7, "erf({x}) = {} vs {e}", erf(x));
        }
        assert!((gelu(1.0) - 0.841_344_7).abs() < 1e-6);
        assert_eq!(gelu(0.0), 0.0);
        assert!(gelu(-10.0).abs() < 1e-6);
    }

    #[test]
    fn every_product_path_agrees() {
        let (out, inp) = (12, 40);
        let w: Vec<f32> = (0..out * inp)
            .map(|i| ((i * 31 % 97) as f32 - 48.0) / 48.0)
            .collect();
        for n in [1, 3, 5, 6, 16, 17, 30] {
            let x = DMatrix::from_fn(inp, n, |r, c| ((r * 7 + c * 13) % 23) as f32 / 23.0 - 0.5);
            let plain = DMatrix::from_row_slice(out, inp, &w) * &x;
            let lin = Linear {
                w: w.clone(),
                out,
                inp,
                b: DVector::zeros(out),
            };
            for (name, y) in [
                ("apply", lin.apply(&x)),
                ("few", few_columns(&w, out, inp, &x)),
                ("portable", few_columns_portable(&w, out, inp, &x)),
            ] {
                let d = (&y - &plain).abs().max();
                assert!(d < 1e-5, "{name} n={n}: {d}");
            }
        }
    }

    #[test]
    fn config_is_validated() {
        let p = Path::new("config.json");
        let good = r#"{"model_type":"bert","hidden_act":"gelu","vocab_size":10,"hidden_size":8,
            "num_hidden_layers":1,"num_attention_heads":2,"intermediate_size":16,
            "max_position_embeddings":12,"type_vocab_size":2,"layer_norm_eps":1e-12}"#;
        let c = BertConfig::from_json(good, p).unwrap();
        assert_eq!((c.hidden_size, c.num_attention_heads), (8, 2));
        for (from, to) in [
            ("\"bert\"", "\"gpt2\""),
            ("\"gelu\"", "\"relu\""),
            ("\"num_attention_heads\":2", "\"num_attention_heads\":3"),
            ("\"hidden_size\":8", "\"hidden_size\":0"),
            ("\"vocab_size\":10,", ""),
        ] {
            let bad = good.replace(from, to);
            assert!(BertConfig::from_json(&bad, p).is_err(), "{bad}");
        }
        assert!(BertConfig::from_json("[", p).is_err());
    }
}
