//! Plane geometry for drawing: splitting curves at gaps, clipping them to the plot's
//! rectangle (Liang–Barsky), markers spaced along a curve, rectangles hit by a curve (where a
//! legend may not go), and linear interpolation (the difference panel).

/// A rectangle `x0 ..= x1` × `y0 ..= y1` (`x0 <= x1`, `y0 <= y1`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rect {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
}

impl Rect {
    pub fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x0 && x <= self.x1 && y >= self.y0 && y <= self.y1
    }

    /// The rectangle grown by `d` on every side.
    pub fn grown(&self, d: f64) -> Rect {
        Rect {
            x0: self.x0 - d,
            x1: self.x1 + d,
            y0: self.y0 - d,
            y1: self.y1 + d,
        }
    }

    /// The part `t0 ..= t1` of the segment `a → b` inside the rectangle (Liang–Barsky),
    /// `None` if it misses it.
    pub fn clip_segment(&self, a: (f64, f64), b: (f64, f64)) -> Option<(f64, f64)> {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in [
            (-dx, a.0 - self.x0),
            (dx, self.x1 - a.0),
            (-dy, a.1 - self.y0),
            (dy, self.y1 - a.1),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
        (t0 <= t1).then_some((t0, t1))
    }

    /// True if the polyline passes through the rectangle.
    pub fn hit_by(&self, line: &[(f64, f64)]) -> bool {
        match line {
            [] => false,
            [p] => self.contains(*p),
            _ => line
                .windows(2)
                .any(|w| self.clip_segment(w[0], w[1]).is_some()),
        }
    }
}

/// The runs of finite points of a curve (a NaN or an infinity ends a run).
pub(crate) fn finite_runs(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut run = Vec::new();
    for &(x, y) in points {
        if x.is_finite() && y.is_finite() {
            run.push((x, y));
        } else if !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

fn lerp(a: (f64, f64), b: (f64, f64), t: f64) -> (f64, f64) {
    (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
}

/// The parts of a polyline inside the rectangle, each a polyline of its own; points where it
/// leaves and enters are interpolated.
pub(crate) fn clip_polyline(line: &[(f64, f64)], r: &Rect) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    if line.len() == 1 {
        if r.contains(line[0]) {
            out.push(line.to_vec());
        }
        return out;
    }
    for w in line.windows(2) {
        let (a, b) = (w[0], w[1]);
        match r.clip_segment(a, b) {
            None => {
                if cur.len() > 1 {
                    out.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
            Some((t0, t1)) => {
                let (p, q) = (lerp(a, b, t0), lerp(a, b, t1));
                if cur.is_empty() || t0 > 0.0 {
                    if cur.len() > 1 {
                        out.push(std::mem::take(&mut cur));
                    }
                    cur = vec![p];
                }
                cur.push(q);
                if t1 < 1.0 {
                    out.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if cur.len() > 1 {
        out.push(cur);
    }
    out
}

/// Points (and the direction there, radians) every `spacing` along a polyline, the first at
/// `offset` from its start.
pub(crate) fn along(line: &[(f64, f64)], spacing: f64, offset: f64) -> Vec<((f64, f64), f64)> {
    let mut out = Vec::new();
    let mut next = offset;
    let mut walked = 0.0;
    for w in line.windows(2) {
        let (a, b) = (w[0], w[1]);
        let d = (b.0 - a.0).hypot(b.1 - a.1);
        if d == 0.0 {
            continue;
        }
        let angle = (b.1 - a.1).atan2(b.0 - a.0);
        while next <= walked + d {
            out.push((lerp(a, b, (next - walked) / d), angle));
            next += spacing;
        }
        walked += d;
    }
    out
}

/// The value at `x` of the piecewise-linear function through `(xs, ys)` (`xs` ascending);
/// NaN outside `xs`'s range.
pub(crate) fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len().min(ys.len());
    if n == 0 || !(x >= xs[0] && x <= xs[n - 1]) {
        return f64::NAN;
    }
    let i = xs[..n].partition_point(|&v| v < x);
    if i < n && xs[i] == x {
        return ys[i];
    }
    if i == 0 {
        return ys[0];
    }
    let (x0, x1, y0, y1) = (xs[i - 1], xs[i], ys[i - 1], ys[i]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: Rect = Rect {
        x0: 0.0,
        x1: 1.0,
        y0: 0.0,
        y1: 1.0,
    };

    #[test]
    fn clipping_keeps_the_inside_and_interpolates_the_edges() {
        let line = [(-1.0, 0.5), (0.5, 0.5), (0.5, 2.0), (0.8, 0.2), (2.0, 0.2)];
        let parts = clip_polyline(&line, &R);
        assert_eq!(parts.len(), 2);
        assert_eq!(parts[0], [(0.0, 0.5), (0.5, 0.5), (0.5, 1.0)]);
        let p = &parts[1];
        assert!((p[0].0 - (0.5 + 0.3 * 1.0 / 1.8)).abs() < 1e-12 && p[0].1 == 1.0);
        assert_eq!(p[p.len() - 1], (1.0, 0.2));
        assert!(clip_polyline(&[(2.0, 2.0), (3.0, 3.0)], &R).is_empty());
    }

    #[test]
    fn runs_split_at_gaps() {
        let pts = [(0.0, 1.0), (1.0, f64::NAN), (2.0, 1.0), (3.0, 2.0)];
        assert_eq!(
            finite_runs(&pts),
            vec![vec![(0.0, 1.0)], vec![(2.0, 1.0), (3.0, 2.0)]]
        );
    }

    #[test]
    fn hits_and_markers() {
        assert!(R.hit_by(&[(-1.0, -1.0), (2.0, 2.0)]));
        assert!(!R.hit_by(&[(-1.0, 2.0), (2.0, 2.0)]));
        let m = along(&[(0.0, 0.0), (10.0, 0.0)], 4.0, 1.0);
        let xs: Vec<f64> = m.iter().map(|(p, _)| p.0).collect();
        assert_eq!(xs, [1.0, 5.0, 9.0]);
    }

    #[test]
    fn interpolation() {
        let xs = [0.0, 1.0, 3.0];
        let ys = [0.0, 2.0, 0.0];
        assert_eq!(interpolate(&xs, &ys, 0.5), 1.0);
        assert_eq!(interpolate(&xs, &ys, 2.0), 1.0);
        assert_eq!(interpolate(&xs, &ys, 3.0), 0.0);
        assert!(interpolate(&xs, &ys, 3.5).is_nan());
    }
}
