//! Safe wrappers around `matrixmultiply::sgemm` for the three products an MLP
//! needs, plus a matrix-vector product for single-state inference.
//!
//! All matrices are row-major `f32`. Each wrapper checks the slice lengths
//! before handing raw pointers to sgemm (a short slice would be undefined
//! behaviour, so these are hard assertions on internal invariants, never
//! reachable from user input: every caller sizes its buffers from the same
//! network shape).

/// `y[m, n] = x[m, k] * w[n, k]^T` (an `nn.Linear` forward without bias).
pub fn matmul_xwt(m: usize, k: usize, n: usize, x: &[f32], w: &[f32], y: &mut [f32]) {
    assert!(x.len() >= m * k && w.len() >= n * k && y.len() >= m * n);
    if m == 0 || n == 0 {
        return;
    }
    // SAFETY: lengths checked above; strides describe row-major x, y and the
    // transpose of row-major w (element (kk, nn) of w^T is w[nn * k + kk]).
    unsafe {
        matrixmultiply::sgemm(
            m,
            k,
            n,
            1.0,
            x.as_ptr(),
            k as isize,
            1,
            w.as_ptr(),
            1,
            k as isize,
            0.0,
            y.as_mut_ptr(),
            n as isize,
            1,
        );
    }
}

/// `c[m, n] = a[r, m]^T * b[r, n]` (weight gradient: `dY^T X`).
pub fn matmul_atb(r: usize, m: usize, n: usize, a: &[f32], b: &[f32], c: &mut [f32]) {
    assert!(a.len() >= r * m && b.len() >= r * n && c.len() >= m * n);
    if m == 0 || n == 0 {
        return;
    }
    // SAFETY: lengths checked above; element (mm, rr) of a^T is a[rr * m + mm].
    unsafe {
        matrixmultiply::sgemm(
            m,
            r,
            n,
            1.0,
            a.as_ptr(),
            1,
            m as isize,
            b.as_ptr(),
            n as isize,
            1,
            0.0,
            c.as_mut_ptr(),
            n as isize,
            1,
        );
    }
}

/// `c[m, n] = a[m, k] * b[k, n]` (input gradient: `dY W`).
pub fn matmul_ab(m: usize, k: usize, n: usize, a: &[f32], b: &[f32], c: &mut [f32]) {
    assert!(a.len() >= m * k && b.len() >= k * n && c.len() >= m * n);
    if m == 0 || n == 0 {
        return;
    }
    // SAFETY: lengths checked above; all three are plain row-major.
    unsafe {
        matrixmultiply::sgemm(
            m,
            k,
            n,
            1.0,
            a.as_ptr(),
            k as isize,
            1,
            b.as_ptr(),
            n as isize,
            1,
            0.0,
            c.as_mut_ptr(),
            n as isize,
            1,
        );
    }
}

/// Dot product with eight independent accumulators so that the compiler can
/// keep them in one SIMD register (a single running sum would serialise on
/// the add latency).
#[inline]
pub fn dot(a: &[f32], b: &[f32]) -> f32 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f32; 8];
    let chunks = n / 8;
    for c in 0..chunks {
        let aa = &a[c * 8..c * 8 + 8];
        let bb = &b[c * 8..c * 8 + 8];
        for l in 0..8 {
            acc[l] += aa[l] * bb[l];
        }
    }
    let mut s = ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
    for i in chunks * 8..n {
        s += a[i] * b[i];
    }
    s
}

/// `y[n] = w[n, k] * x[k] + b[n]`.
#[inline]
pub fn matvec_bias(k: usize, n: usize, w: &[f32], b: &[f32], x: &[f32], y: &mut [f32]) {
    for ((row, &bias), out) in w.chunks_exact(k).take(n).zip(b).zip(y.iter_mut()) {
        *out = dot(row, &x[..k]) + bias;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naive(m: usize, k: usize, n: usize, a: impl Fn(usize, usize) -> f32, b: impl Fn(usize, usize) -> f32) -> Vec<f32> {
        let mut c = vec![0.0; m * n];
        for i in 0..m {
            for j in 0..n {
                c[i * n + j] = (0..k).map(|l| a(i, l) * b(l, j)).sum();
            }
        }
        c
    }

    fn close(a: &[f32], b: &[f32]) {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= 1e-4 * (1.0 + y.abs()), "{x} vs {y}");
        }
    }

    #[test]
    fn products_match_naive() {
        let (m, k, n) = (5, 7, 3);
        let x: Vec<f32> = (0..m * k).map(|i| (i as f32 * 0.37).sin()).collect();
        let w: Vec<f32> = (0..n * k).map(|i| (i as f32 * 0.71).cos()).collect();
        let mut y = vec![0.0; m * n];
        matmul_xwt(m, k, n, &x, &w, &mut y);
        close(&y, &naive(m, k, n, |i, l| x[i * k + l], |l, j| w[j * k + l]));

        let r = 4;
        let a: Vec<f32> = (0..r * m).map(|i| (i as f32 * 0.3).sin()).collect();
        let b: Vec<f32> = (0..r * n).map(|i| (i as f32 * 0.9).cos()).collect();
        let mut c = vec![0.0; m * n];
        matmul_atb(r, m, n, &a, &b, &mut c);
        close(&c, &naive(m, r, n, |i, l| a[l * m + i], |l, j| b[l * n + j]));

        let b2: Vec<f32> = (0..k * n).map(|i| (i as f32 * 0.5).sin()).collect();
        let mut c2 = vec![0.0; m * n];
        matmul_ab(m, k, n, &x, &b2, &mut c2);
        close(&c2, &naive(m, k, n, |i, l| x[i * k + l], |l, j| b2[l * n + j]));

        let bias = [0.5, -1.0, 2.0];
        let mut yv = [0.0; 3];
        matvec_bias(k, n, &w, &bias, &x[..k], &mut yv);
        let expect: Vec<f32> = (0..n).map(|j| y[j] + bias[j]).collect();
        close(&yv, &expect);
    }

    #[test]
    fn dot_handles_tails() {
        for n in [0usize, 1, 7, 8, 9, 17, 128] {
            let a: Vec<f32> = (0..n).map(|i| i as f32).collect();
            let b: Vec<f32> = (0..n).map(|i| 1.0 - i as f32 * 0.5).collect();
            let expect: f32 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            assert!((dot(&a, &b) - expect).abs() <= 1e-3 * (1.0 + expect.abs()));
        }
    }
}
