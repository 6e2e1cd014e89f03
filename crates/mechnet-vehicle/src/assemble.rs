//! The second-order description made first order: the state (x, ẋ − M⁻¹E₁u, ξ) and its
//! matrices A, B, C, D and D₁, in any field.

use mechnet_algebra::{Mat, Scalar};
use num_traits::Zero;

use crate::CodegenError;
use crate::matrix::row;
use crate::mechanics::{Mechanics, OutputDef};

/// `Ok` when a row of `len` coefficients has the `want` a model's shape gives it.
fn row_length(len: usize, want: usize) -> Result<(), mechnet_algebra::ShapeError> {
    if len == want {
        return Ok(());
    }
    let e = mechnet_algebra::ShapeError { left: (1, len), right: (1, want) };
    debug_assert!(false, "{e}");
    Err(e)
}

/// The four matrices and names of a model, in field `T`.
pub(crate) struct Assembled<T> {
    pub(crate) a: Mat<T>,
    pub(crate) b: Mat<T>,
    pub(crate) c: Mat<T>,
    pub(crate) d: Mat<T>,
    pub(crate) d_dot: Mat<T>,
    pub(crate) states: Vec<String>,
}

pub(crate) fn assemble<T: Scalar>(mech: &Mechanics<T>, outputs: &[OutputDef<T>]) -> Result<Assembled<T>, CodegenError> {
    let cv = |x: &T| x.clone();
    let cm = |m: &Mat<T>| m.clone();
    let cr = |v: &[T]| row(v);
    let n = mech.coords.len();
    let nu = mech.inputs.len();
    let (mut mass, mut damping, mut stiffness) = (cm(&mech.mass), cm(&mech.damping), cm(&mech.stiffness));
    let sizes: Vec<usize> = mech.mounts.iter().map(|m| m.model.c.len()).collect();
    let m_total: usize = sizes.iter().sum();
    let mut g: Mat<T> = Mat::zeros(n, m_total);
    let mut offset = 0;
    for (mount, &size) in mech.mounts.iter().zip(&sizes) {
        let mut llt: Mat<T> = Mat::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                llt.set(i, j, mount.l[i].clone() * mount.l[j].clone());
            }
        }
        stiffness = stiffness.add_scaled(&llt, &cv(&mount.model.poly[0]))?;
        damping = damping.add_scaled(&llt, &cv(&mount.model.poly[1]))?;
        mass = mass.add_scaled(&llt, &cv(&mount.model.poly[2]))?;
        // Generalized force −Lᵀ·(C ξ).
        for i in 0..n {
            for (k, ck) in mount.model.c.iter().enumerate() {
                g.set(i, offset + k, -(mount.l[i].clone() * ck.clone()));
            }
        }
        offset += size;
    }
    let minv = mass.inverse().ok_or_else(|| CodegenError::SingularMass(mech.mounts[0].label.clone()))?;
    let w = minv.mul(&cm(&mech.e1));
    let minus = -T::one();
    let e_eff = cm(&mech.e0).add_scaled(&damping.mul(&w), &minus)?;
    let ns = 2 * n + m_total;
    let (mk, mc, mg, me) = (minv.mul(&stiffness), minv.mul(&damping), minv.mul(&g), minv.mul(&e_eff));
    let mut a: Mat<T> = Mat::zeros(ns, ns);
    a.set_block(0, n, &Mat::identity(n));
    a.set_block(n, 0, &mk.scale(&minus));
    a.set_block(n, n, &mc.scale(&minus));
    a.set_block(n, 2 * n, &mg);
    let mut offset = 0;
    for (mount, &size) in mech.mounts.iter().zip(&sizes) {
        // ξ̇ = A ξ + e_m δ, δ = L x.
        a.set_block(2 * n + offset, 2 * n + offset, &cm(&mount.model.a));
        if size > 0 {
            for (j, lj) in mount.l.iter().enumerate() {
                a.set(2 * n + offset + size - 1, j, cv(lj));
            }
        }
        offset += size;
    }
    let mut b: Mat<T> = Mat::zeros(ns, nu);
    b.set_block(0, 0, &w);
    b.set_block(n, 0, &me);
    let p = outputs.len();
    let (mut c, mut d, mut d_dot): (Mat<T>, Mat<T>, Mat<T>) = (Mat::zeros(p, ns), Mat::zeros(p, nu), Mat::zeros(p, nu));
    for (r, o) in outputs.iter().enumerate() {
        // Each output's rows have the model's shape, whichever branch below reads them.
        row_length(o.x.len(), n)?;
        row_length(o.v.len(), n)?;
        row_length(o.acc.len(), n)?;
        row_length(o.u.len(), nu)?;
        if !o.xi.is_empty() {
            row_length(o.xi.len(), m_total)?;
        }
        if o.acc.iter().all(Zero::is_zero) && o.v.iter().all(Zero::is_zero) {
            // Positions and strut states only: the rows are the output's own coefficients.
            for (j, x) in o.x.iter().enumerate() {
                c.set(r, j, x.clone());
            }
            for (j, x) in o.xi.iter().enumerate() {
                c.set(r, 2 * n + j, x.clone());
            }
            for (j, x) in o.u.iter().enumerate() {
                d.set(r, j, x.clone());
            }
            continue;
        }
        let acc = cr(&o.acc);
        let x = cr(&o.x).add_scaled(&acc.mul(&mk), &minus)?;
        let v = cr(&o.v).add_scaled(&acc.mul(&mc), &minus)?;
        let xi_row = if o.xi.is_empty() { Mat::zeros(1, m_total) } else { cr(&o.xi) };
        let xi = xi_row.add_scaled(&acc.mul(&mg), &T::one())?;
        c.set_block(r, 0, &x);
        c.set_block(r, n, &v);
        if m_total > 0 {
            c.set_block(r, 2 * n, &xi);
        }
        let du = cr(&o.u).add_scaled(&cr(&o.v).mul(&w), &T::one())?.add_scaled(&acc.mul(&me), &T::one())?;
        d.set_block(r, 0, &du);
        d_dot.set_block(r, 0, &acc.mul(&w));
    }
    let mut states: Vec<String> = mech.coords.iter().map(|s| (*s).to_owned()).collect();
    // The second half of the state is ẋ − M⁻¹E₁u: a coordinate's velocity only where no input's
    // rate pushes it directly (tyre damping does, through the wheel and whatever an inerter
    // couples to it); elsewhere its name says it is shifted (docs/models.md).
    states.extend(mech.coords.iter().enumerate().map(|(i, s)| {
        if (0..nu).all(|j| w.get(i, j).is_zero()) { format!("{s}_dot") } else { format!("{s}_dot_shifted") }
    }));
    for (mount, &size) in mech.mounts.iter().zip(&sizes) {
        states.extend((1..=size).map(|k| format!("{}_{k}", mount.label)));
    }
    Ok(Assembled { a, b, c, d, d_dot, states })
}
