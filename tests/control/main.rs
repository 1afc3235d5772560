//! Control analysis and design: frequency-domain analysis (`dynsys::freq`, files `freq_*`:
//! Bode and Nyquist data, margins, norms, sensitivity functions, root loci) against
//! python-control 0.10.2 and exact references (tests/data/freq_reference.json, made by
//! tests/data/gen_freq.py), closed forms and the chapter's fin servo.

// issue 13: frequency-domain analysis
mod freq_bad_input;
mod freq_bode;
mod freq_data;
mod freq_margins;
mod freq_norms;
mod freq_nyquist;
mod freq_properties;
mod freq_root_locus;
mod freq_sensitivity;
