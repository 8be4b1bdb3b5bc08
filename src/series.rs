//! Min/max decimation: each bucket of consecutive samples keeps its minimum and its maximum in time order,
//! so peaks (what ISO 2631-5 and the IRF are about) survive any zoom level.

use serde::{Deserialize, Serialize};

/// A decimated signal: times in seconds and values, of equal length.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct SeriesPoints {
    pub t_s: Vec<f64>,
    pub values: Vec<f32>,
}

impl SeriesPoints {
    pub fn len(&self) -> usize {
        self.t_s.len().min(self.values.len())
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Decimates `points` to at most `max_points` (≥ 2) points; fewer points are returned as they are.
pub fn decimate(points: &SeriesPoints, max_points: usize) -> SeriesPoints {
    let n = points.len();
    let max_points = max_points.max(2);
    if n <= max_points {
        return points.clone();
    }
    let buckets = max_points / 2;
    let mut out = SeriesPoints {
        t_s: Vec::with_capacity(buckets * 2),
        values: Vec::with_capacity(buckets * 2),
    };
    for b in 0..buckets {
        let start = b * n / buckets;
        let end = ((b + 1) * n / buckets).min(n);
        let (t, v) = (&points.t_s[start..end], &points.values[start..end]);
        let Some((i_min, _)) = v.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)) else {
            continue;
        };
        let Some((i_max, _)) = v.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)) else {
            continue;
        };
        let (first, second) = if i_min <= i_max {
            (i_min, i_max)
        } else {
            (i_max, i_min)
        };
        out.t_s.push(t[first]);
        out.values.push(v[first]);
        if second != first {
            out.t_s.push(t[second]);
            out.values.push(v[second]);
        }
    }
    out
}

/// Decimates a uniformly sampled signal (sample k at k / rate_hz).
pub fn decimate_uniform(values: &[f32], rate_hz: f64, max_points: usize) -> SeriesPoints {
    let full = SeriesPoints {
        t_s: (0..values.len()).map(|k| k as f64 / rate_hz).collect(),
        values: values.to_vec(),
    };
    decimate(&full, max_points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_every_bucket_extreme() {
        // A spike of 100 at sample 501 and a dip of −50 at 7003 in a ramp must survive decimation to 20 points.
        let mut v: Vec<f32> = (0..10_000).map(|k| (k % 10) as f32).collect();
        v[501] = 100.0;
        v[7003] = -50.0;
        let d = decimate_uniform(&v, 1000.0, 20);
        assert!(d.len() <= 20);
        assert!(d.values.contains(&100.0) && d.values.contains(&-50.0));
        let i = d.values.iter().position(|&x| x == 100.0).unwrap();
        assert!((d.t_s[i] - 0.501).abs() < 1e-12);
        assert!(d.t_s.windows(2).all(|w| w[0] <= w[1]), "time order kept");
    }

    #[test]
    fn short_signals_pass_through() {
        let d = decimate_uniform(&[1.0, 2.0, 3.0], 2.0, 10);
        assert_eq!(d.t_s, vec![0.0, 0.5, 1.0]);
        assert_eq!(d.values, vec![1.0, 2.0, 3.0]);
    }
}
