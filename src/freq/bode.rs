//! Bode data: magnitude and continuous phase of every channel on a frequency grid.

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::FrequencyDomain;
use super::grid::check_grid;
use super::phase::continuous_phase;
use crate::delay::DelayedSystem;
use crate::error::{Error, Result};
use crate::linalg::phase::unwrap;
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

/// Bode data of one channel: `G(jω)`, its magnitude in dB and its phase in degrees,
/// continuous from `ω → 0+` (see [`bode`]).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Bode {
    /// Frequencies ω (rad/s).
    pub w: Vec<f64>,
    /// `G(jω)`.
    pub response: Vec<Complex64>,
    /// `20 log10 |G(jω)|`.
    pub magnitude_db: Vec<f64>,
    /// `arg G(jω)` in degrees, continuous along ω (no jumps of 360°) and from `ω → 0+`.
    pub phase_deg: Vec<f64>,
}

impl Bode {
    /// Bode data of samples `g[k] = G(j w[k])` of an unknown model: the phase is the principal
    /// argument of the first sample, unwrapped along the samples (each within 180° of the one
    /// before). Use [`bode`] for a model: its phase does not depend on the grid.
    ///
    /// # Errors
    /// As the grid checks of [`bode`]; [`Error::DimensionMismatch`] if `g` and `w` differ in
    /// length.
    pub fn from_response(w: &[f64], g: &[Complex64]) -> Result<Bode> {
        check_grid(w)?;
        if g.len() != w.len() {
            return Err(Error::DimensionMismatch {
                what: "frequency response samples (one per frequency)".into(),
                expected: (w.len(), 1),
                found: (g.len(), 1),
            });
        }
        let mut phase_deg: Vec<f64> = g.iter().map(|z| z.arg().to_degrees()).collect();
        unwrap(&mut phase_deg, 360.0);
        Ok(Bode::with_phase(w, g.to_vec(), phase_deg))
    }

    fn with_phase(w: &[f64], response: Vec<Complex64>, phase_deg: Vec<f64>) -> Bode {
        Bode {
            w: w.to_vec(),
            magnitude_db: response.iter().map(|z| 20.0 * z.norm().log10()).collect(),
            response,
            phase_deg,
        }
    }

    /// `|G(jω)|`.
    pub fn magnitude(&self) -> Vec<f64> {
        self.response.iter().map(|z| z.norm()).collect()
    }

    /// The phase in radians.
    pub fn phase_rad(&self) -> Vec<f64> {
        self.phase_deg.iter().map(|p| p.to_radians()).collect()
    }
}

/// Bode data of every channel of a model, `(output, input)`.
#[derive(Debug, Clone, PartialEq)]
pub struct BodeMatrix {
    w: Vec<f64>,
    n_outputs: usize,
    n_inputs: usize,
    channels: Vec<Bode>,
}

impl BodeMatrix {
    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.n_outputs
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// The frequencies (rad/s).
    pub fn w(&self) -> &[f64] {
        &self.w
    }

    /// The Bode data from input `input` to output `output`.
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for a bad index.
    pub fn channel(&self, output: usize, input: usize) -> Result<&Bode> {
        crate::error::check_index("output", output, self.n_outputs)?;
        crate::error::check_index("input", input, self.n_inputs)?;
        Ok(&self.channels[output * self.n_inputs + input])
    }

    /// The response matrices `G(jω)` (outputs × inputs), one per frequency.
    pub fn responses(&self) -> Vec<DMatrix<Complex64>> {
        (0..self.w().len())
            .map(|k| {
                DMatrix::from_fn(self.n_outputs, self.n_inputs, |o, i| {
                    self.channels[o * self.n_inputs + i].response[k]
                })
            })
            .collect()
    }
}

/// Bode data of every channel of a model at the frequencies `w` (rad/s): `G(jω)`, magnitude in
/// dB and the phase in degrees, continuous from `ω → 0+` whatever the grid (for rational
/// channels from the factors, with delays by continuation; see [`freq`](super)). python-control:
/// `frequency_response` / `bode_plot`; MATLAB: `bode`.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::freq::bode;
/// // the motor's angle, an integrator and two lags: the phase goes from -90 to -270 degrees
/// let g = TransferFunction::new(&[50.0], &[1.0, 62.5, 100.0, 0.0])?;
/// let b = bode(&g, &[1e-3, 1e3, 1e6])?;
/// let ch = b.channel(0, 0)?;
/// assert!((ch.phase_deg[0] + 90.0).abs() < 0.1 && (ch.phase_deg[2] + 270.0).abs() < 1e-2);
/// assert!((ch.magnitude_db[0] - 20.0 * (50.0 / 100.0 / 1e-3f64).log10()).abs() < 1e-3);
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// [`Error::Empty`] for an empty grid, [`Error::NonFinite`] for a NaN or infinite frequency,
/// [`Error::InvalidParameter`] for a negative one, [`Error::Invalid`] for a grid that does not
/// increase; as the poles and zeros of the channels.
pub fn bode<M: FrequencyDomain + ?Sized>(sys: &M, w: &[f64]) -> Result<BodeMatrix> {
    check_grid(w)?;
    let model = sys.freq_model()?;
    let (p, m) = (model.n_outputs(), model.n_inputs());
    let values: Vec<DMatrix<Complex64>> = w.iter().map(|&wk| model.response(wk)).collect();
    let mut channels = Vec::with_capacity(p * m);
    for o in 0..p {
        for i in 0..m {
            let ch = model.channel(o, i)?;
            let response: Vec<Complex64> = values.iter().map(|g| g[(o, i)]).collect();
            let phase = continuous_phase(&ch, w, &response)?;
            let phase_deg = phase.iter().map(|x| x.to_degrees()).collect();
            channels.push(Bode::with_phase(w, response, phase_deg));
        }
    }
    Ok(BodeMatrix {
        w: w.to_vec(),
        n_outputs: p,
        n_inputs: m,
        channels,
    })
}

impl TransferFunction {
    /// Bode data at `w` (rad/s), the phase continuous from `ω → 0+` ([`bode`]).
    ///
    /// # Errors
    /// As [`bode`].
    pub fn bode(&self, w: &[f64]) -> Result<Bode> {
        let mut b = bode(self, w)?;
        Ok(b.channels.swap_remove(0))
    }
}

impl StateSpace {
    /// Bode data of every channel at `w` (rad/s) ([`bode`]).
    ///
    /// # Errors
    /// As [`bode`].
    pub fn bode(&self, w: &[f64]) -> Result<BodeMatrix> {
        bode(self, w)
    }
}

impl DelayedSystem {
    /// Bode data of every channel at `w` (rad/s), with the exact delays ([`bode`]).
    ///
    /// # Errors
    /// As [`bode`].
    pub fn bode(&self, w: &[f64]) -> Result<BodeMatrix> {
        bode(self, w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::logspace;

    #[test]
    fn phase_unwraps() {
        // triple lag: -270 degrees must not wrap to +90 (moved here from analysis)
        let g = TransferFunction::new(&[1.0], &[1.0, 3.0, 3.0, 1.0]).unwrap();
        let w = logspace(-2.0, 3.0, 200).unwrap();
        let b = g.bode(&w).unwrap();
        assert!((b.phase_deg.last().unwrap() + 270.0).abs() < 1.0);
        assert!(b.phase_deg.windows(2).all(|p| p[1] <= p[0] + 1e-9));
    }

    #[test]
    fn delayed_phase_is_followed_between_coarse_points() {
        // e^{-s}/(s + 1) on three points a decade apart: the delay alone turns the phase by
        // -100 rad at the last one
        let g = TransferFunction::new(&[1.0], &[1.0, 1.0]).unwrap();
        let d = DelayedSystem::from_transfer_function(&g, 1.0, 0.0).unwrap();
        let w = [1.0, 10.0, 100.0];
        let b = d.bode(&w).unwrap();
        let ch = b.channel(0, 0).unwrap();
        for (k, &wk) in w.iter().enumerate() {
            let want = -(wk.atan() + wk).to_degrees();
            assert!(
                (ch.phase_deg[k] - want).abs() < 1e-9,
                "{} vs {want}",
                ch.phase_deg[k]
            );
        }
    }
}
