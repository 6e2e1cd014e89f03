//! Each vehicle model's equations: its second-order description M ẍ + C ẋ + K x = E₀ u + E₁ u̇
//! with its struts, and its outputs, in any field.

use mechnet_algebra::{BigRational, Mat, Scalar};
use mechnet_network::{Vehicle, VehicleModel};
use num_traits::Zero;

use crate::Admittances;
use crate::CodegenError;
use crate::matrix::{diag, from_rows, q, unit_vector};
use crate::strut::{Mount, StrutModel};

/// An output as a combination of positions, velocities, accelerations, strut states, inputs.
pub(crate) struct OutputDef<T> {
    pub(crate) name: &'static str,
    pub(crate) x: Vec<T>,
    pub(crate) v: Vec<T>,
    pub(crate) acc: Vec<T>,
    pub(crate) xi: Vec<T>,
    pub(crate) u: Vec<T>,
    /// For a strut's force: which strut (evaluated as Z(s)·δ in frequency responses).
    pub(crate) strut: Option<usize>,
}

/// The vehicle's second-order description before it is made first order.
pub(crate) struct Mechanics<T> {
    pub(crate) coords: Vec<&'static str>,
    pub(crate) inputs: Vec<&'static str>,
    pub(crate) mass: Mat<T>,
    pub(crate) damping: Mat<T>,
    pub(crate) stiffness: Mat<T>,
    pub(crate) e0: Mat<T>,
    pub(crate) e1: Mat<T>,
    pub(crate) mounts: Vec<Mount<T>>,
}

/// The vehicle's second-order description and its outputs, in field `T`.
pub(crate) fn mechanics<T: Scalar>(
    vehicle: &Vehicle,
    struts: &(impl Admittances<T> + ?Sized),
) -> Result<(Mechanics<T>, Vec<OutputDef<T>>), CodegenError> {
    let field = |name: &str| vehicle.quantity(name);
    let cv = |x: &BigRational| T::from_rational(x);
    // The quantities every wheel of a quarter or roll-plane half car shares.
    let wheel =
        || (field("motion_ratio"), cv(field("tyre_stiffness")), cv(field("tyre_damping")), cv(field("unsprung_mass")));
    // Names come from the model's description; the equations below are in its order.
    let described = vehicle.model.description();
    match vehicle.model {
        VehicleModel::QuarterCar => {
            let body = cv(field("sprung_mass"));
            let (mr, ref kt, ref ct, ref mu) = wheel();
            let only = vehicle.struts[0];
            // x = (zs, zu); u = (zr, fs).
            let mut mech = Mechanics {
                coords: described.coordinates.to_vec(),
                inputs: described.inputs.iter().map(|i| i.name).collect(),
                mass: diag(&[body.clone(), mu.clone()]),
                damping: diag(&[q(0), ct.clone()]),
                stiffness: diag(&[q(0), kt.clone()]),
                e0: from_rows(&[vec![q(0), q(1)], vec![kt.clone(), q(0)]]),
                e1: from_rows(&[vec![q(0), q(0)], vec![ct.clone(), q(0)]]),
                mounts: Vec::new(),
            };
            mech.mounts.push(Mount {
                l: vec![q(-1), q(1)],
                model: StrutModel::new(struts.name(only), struts.admittance_in(only), mr)?,
                label: "strut".into(),
            });
            let zero = || vec![q(0); 2];
            let unit = |i: usize| {
                let mut v = zero();
                v[i] = q(1);
                v
            };
            let outputs = vec![
                OutputDef::linear("zs", unit(0), zero(), vec![q(0); 2]),
                OutputDef::linear("zs_acc", zero(), unit(0), vec![q(0); 2]),
                OutputDef::linear("zu", unit(1), zero(), vec![q(0); 2]),
                OutputDef::linear("travel", vec![q(1), q(-1)], zero(), vec![q(0); 2]),
                OutputDef::linear("tyre", unit(1), zero(), vec![q(-1), q(0)]),
                strut_force(&mech, 0, "strut_force"),
            ];
            Ok((mech, outputs))
        }
        VehicleModel::HalfCar => {
            // x = (z, roll, zu_left, zu_right); body points z ∓ a·roll (roll > 0 lifts the right).
            let (body, inertia, half_track) =
                (cv(field("body_mass")), cv(field("roll_inertia")), cv(field("half_track")));
            let (mr, ref kt, ref ct, ref mu) = wheel();
            let (left, right) = (vehicle.struts[0], vehicle.struts[1]);
            let a = &half_track;
            let mut mech = Mechanics {
                coords: described.coordinates.to_vec(),
                inputs: described.inputs.iter().map(|i| i.name).collect(),
                mass: diag(&[body.clone(), inertia.clone(), mu.clone(), mu.clone()]),
                damping: diag(&[q(0), q(0), ct.clone(), ct.clone()]),
                stiffness: diag(&[q(0), q(0), kt.clone(), kt.clone()]),
                e0: from_rows(&[
                    vec![q(0), q(0), q(1), q(0)],
                    vec![q(0), q(0), q(0), q(1)],
                    vec![kt.clone(), q(0), q(0), q(0)],
                    vec![q(0), kt.clone(), q(0), q(0)],
                ]),
                e1: from_rows(&[
                    vec![q(0); 4],
                    vec![q(0); 4],
                    vec![ct.clone(), q(0), q(0), q(0)],
                    vec![q(0), ct.clone(), q(0), q(0)],
                ]),
                mounts: Vec::new(),
            };
            mech.mounts.push(Mount {
                l: vec![q(-1), a.clone(), q(1), q(0)],
                model: StrutModel::new(struts.name(left), struts.admittance_in(left), mr)?,
                label: "strut_left".into(),
            });
            mech.mounts.push(Mount {
                l: vec![q(-1), -a.clone(), q(0), q(1)],
                model: if right == left {
                    mech.mounts[0].model.clone()
                } else {
                    StrutModel::new(struts.name(right), struts.admittance_in(right), mr)?
                },
                label: "strut_right".into(),
            });
            let zero = || vec![q(0); 4];
            let unit = |i: usize| {
                let mut v = zero();
                v[i] = q(1);
                v
            };
            let none = || vec![q(0); 4];
            let outputs = vec![
                OutputDef::linear("z", unit(0), zero(), none()),
                OutputDef::linear("z_acc", zero(), unit(0), none()),
                OutputDef::linear("roll", unit(1), zero(), none()),
                OutputDef::linear("roll_acc", zero(), unit(1), none()),
                OutputDef::linear("travel_left", vec![q(1), -a.clone(), q(-1), q(0)], zero(), none()),
                OutputDef::linear("travel_right", vec![q(1), a.clone(), q(0), q(-1)], zero(), none()),
                OutputDef::linear("tyre_left", unit(2), zero(), vec![q(-1), q(0), q(0), q(0)]),
                OutputDef::linear("tyre_right", unit(3), zero(), vec![q(0), q(-1), q(0), q(0)]),
                strut_force(&mech, 0, "strut_force_left"),
                strut_force(&mech, 1, "strut_force_right"),
            ];
            Ok((mech, outputs))
        }
        VehicleModel::PitchCar => {
            // x = (z, pitch, zu_front, zu_rear); body points z + a·pitch (front) and
            // z − b·pitch (rear): pitch > 0 lifts the front.
            let (body, inertia) = (cv(field("body_mass")), cv(field("pitch_inertia")));
            let (a, b) = (cv(field("front_axle")), cv(field("rear_axle")));
            let (mf, mr_) = (cv(field("front_unsprung_mass")), cv(field("rear_unsprung_mass")));
            let (ktf, ktr) = (cv(field("front_tyre_stiffness")), cv(field("rear_tyre_stiffness")));
            let (ctf, ctr) = (cv(field("front_tyre_damping")), cv(field("rear_tyre_damping")));
            let (front, rear) = (vehicle.struts[0], vehicle.struts[1]);
            let mut mech = Mechanics {
                coords: described.coordinates.to_vec(),
                inputs: described.inputs.iter().map(|i| i.name).collect(),
                mass: diag(&[body, inertia, mf, mr_]),
                damping: diag(&[q(0), q(0), ctf.clone(), ctr.clone()]),
                stiffness: diag(&[q(0), q(0), ktf.clone(), ktr.clone()]),
                // u = (zr_front, zr_rear, fs, mp).
                e0: from_rows(&[
                    vec![q(0), q(0), q(1), q(0)],
                    vec![q(0), q(0), q(0), q(1)],
                    vec![ktf, q(0), q(0), q(0)],
                    vec![q(0), ktr, q(0), q(0)],
                ]),
                e1: from_rows(&[
                    vec![q(0); 4],
                    vec![q(0); 4],
                    vec![ctf, q(0), q(0), q(0)],
                    vec![q(0), ctr, q(0), q(0)],
                ]),
                mounts: Vec::new(),
            };
            mech.mounts.push(Mount {
                l: vec![q(-1), -a.clone(), q(1), q(0)],
                model: StrutModel::new(struts.name(front), struts.admittance_in(front), field("front_motion_ratio"))?,
                label: "strut_front".into(),
            });
            mech.mounts.push(Mount {
                l: vec![q(-1), b.clone(), q(0), q(1)],
                model: StrutModel::new(struts.name(rear), struts.admittance_in(rear), field("rear_motion_ratio"))?,
                label: "strut_rear".into(),
            });
            let (zero, unit) = (|| vec![q(0); 4], |i: usize| unit_vector(4, i));
            let output = |name, x, acc, u| OutputDef::linear(name, x, acc, u);
            let outputs = vec![
                output("z", unit(0), zero(), zero()),
                output("z_acc", zero(), unit(0), zero()),
                output("pitch", unit(1), zero(), zero()),
                output("pitch_acc", zero(), unit(1), zero()),
                output("zu_front", unit(2), zero(), zero()),
                output("zu_rear", unit(3), zero(), zero()),
                output("travel_front", vec![q(1), a.clone(), q(-1), q(0)], zero(), zero()),
                output("travel_rear", vec![q(1), -b.clone(), q(0), q(-1)], zero(), zero()),
                output("tyre_front", unit(2), zero(), vec![q(-1), q(0), q(0), q(0)]),
                output("tyre_rear", unit(3), zero(), vec![q(0), q(-1), q(0), q(0)]),
                strut_force(&mech, 0, "strut_force_front"),
                strut_force(&mech, 1, "strut_force_rear"),
            ];
            Ok((mech, outputs))
        }
        VehicleModel::FullCar => {
            // x = (z, pitch, roll, zu_fl, zu_fr, zu_rl, zu_rr). Body points: front
            // z + a·pitch, rear z − b·pitch; right + track/2·roll, left − (pitch > 0 lifts the
            // front, roll > 0 the right side).
            let (a, b) = (cv(field("front_axle")), cv(field("rear_axle")));
            let half = |t: &str| cv(&(field(t) / BigRational::from_integer(2.into())));
            let (tf, tr) = (half("front_track"), half("rear_track"));
            let n = 7;
            let point = |front: bool, right: bool| {
                let mut p = vec![q(0); n];
                p[0] = q(1);
                p[1] = if front { a.clone() } else { -b.clone() };
                let t = if front { tf.clone() } else { tr.clone() };
                p[2] = if right { t } else { -t };
                p
            };
            // The corners in the description's order, with their wheel coordinate.
            let corners = [(true, false, 3), (true, true, 4), (false, false, 5), (false, true, 6)];
            // A corner's field: its axle's of the (front, rear) pair.
            let axle = |front: bool, (f, r): (&str, &str)| field(if front { f } else { r });
            let mut mass = vec![cv(field("body_mass")), cv(field("pitch_inertia")), cv(field("roll_inertia"))];
            let (mut kt, mut ct) = (vec![q(0); 3], vec![q(0); 3]);
            for &(front, _, _) in &corners {
                mass.push(cv(axle(front, ("front_unsprung_mass", "rear_unsprung_mass"))));
                kt.push(cv(axle(front, ("front_tyre_stiffness", "rear_tyre_stiffness"))));
                ct.push(cv(axle(front, ("front_tyre_damping", "rear_tyre_damping"))));
            }
            // u = (zr_fl, zr_fr, zr_rl, zr_rr, fs, mp, ms): each road under its corner, the
            // loads on heave, pitch and roll.
            let mut e0 = Mat::zeros(n, 7);
            let mut e1 = Mat::zeros(n, 7);
            for (c, &(_, _, w)) in corners.iter().enumerate() {
                e0.set(w, c, kt[w].clone());
                e1.set(w, c, ct[w].clone());
            }
            for body in 0..3 {
                e0.set(body, 4 + body, q(1));
            }
            let mut mech = Mechanics {
                coords: described.coordinates.to_vec(),
                inputs: described.inputs.iter().map(|i| i.name).collect(),
                mass: diag(&mass),
                damping: diag(&ct),
                stiffness: diag(&kt),
                e0,
                e1,
                mounts: Vec::new(),
            };
            // Each corner's strut: δ' = zu − body point (the travel's negative).
            let mount_l = |front: bool, right: bool, w: usize| {
                let mut l: Vec<T> = point(front, right).into_iter().map(|x| -x).collect();
                l[w] = q(1);
                l
            };
            let labels = ["strut_fl", "strut_fr", "strut_rl", "strut_rr"];
            for (c, &(front, right, w)) in corners.iter().enumerate() {
                let network = vehicle.struts[c];
                let shared = (0..c).find(|&d| vehicle.struts[d] == network && corners[d].0 == front);
                let model = match shared {
                    Some(d) => mech.mounts[d].model.clone(),
                    None => StrutModel::new(
                        struts.name(network),
                        struts.admittance_in(network),
                        axle(front, ("front_motion_ratio", "rear_motion_ratio")),
                    )?,
                };
                mech.mounts.push(Mount { l: mount_l(front, right, w), model, label: labels[c].into() });
            }
            // Anti-roll bars: a rate K at the wheels acting on δ_L − δ_R, as a spring of K/2 on
            // that difference (so each wheel feels K·δ in pure roll, and nothing in heave).
            for (front, name) in [(true, "front_anti_roll"), (false, "rear_anti_roll")] {
                let rate = field(name);
                let device = vehicle.devices.get(name);
                if rate.is_zero() && device.is_none() {
                    continue;
                }
                let (left, right) = if front { (0, 1) } else { (2, 3) };
                let l: Vec<T> =
                    mech.mounts[left].l.iter().zip(&mech.mounts[right].l).map(|(x, y)| x.clone() - y.clone()).collect();
                // K/2 as an admittance: (K/2)/s for a rate, Q(s)/2 for a network (K = s·Q).
                let half = BigRational::new(1.into(), 2.into());
                let q_bar = match device {
                    Some(&network) => {
                        let (n, d) = struts.admittance_in(network);
                        (n.into_iter().map(|x| x * T::from_rational(&half)).collect(), d)
                    }
                    None => (vec![T::from_rational(&(rate * half))], vec![T::zero(), T::one()]),
                };
                let model = StrutModel::new(name, q_bar, &BigRational::from_integer(1.into()))?;
                mech.mounts.push(Mount { l, model, label: name.into() });
            }
            let (zero, unit) = (|| vec![q(0); n], |i: usize| unit_vector(n, i));
            let output = |name, x, acc, u| OutputDef::linear(name, x, acc, u);
            let no_input = || vec![q(0); 7];
            let mut outputs = vec![
                output("z", unit(0), zero(), no_input()),
                output("z_acc", zero(), unit(0), no_input()),
                output("pitch", unit(1), zero(), no_input()),
                output("pitch_acc", zero(), unit(1), no_input()),
                output("roll", unit(2), zero(), no_input()),
                output("roll_acc", zero(), unit(2), no_input()),
            ];
            let corner_names = [
                ["zu_fl", "travel_fl", "tyre_fl", "strut_force_fl"],
                ["zu_fr", "travel_fr", "tyre_fr", "strut_force_fr"],
                ["zu_rl", "travel_rl", "tyre_rl", "strut_force_rl"],
                ["zu_rr", "travel_rr", "tyre_rr", "strut_force_rr"],
            ];
            for (c, &(_, _, w)) in corners.iter().enumerate() {
                outputs.push(output(corner_names[c][0], unit(w), zero(), no_input()));
            }
            for (c, &(front, right, w)) in corners.iter().enumerate() {
                let mut travel = point(front, right);
                travel[w] = q(-1);
                outputs.push(output(corner_names[c][1], travel, zero(), no_input()));
            }
            for (c, &(_, _, w)) in corners.iter().enumerate() {
                let mut road = no_input();
                road[c] = q(-1);
                outputs.push(output(corner_names[c][2], unit(w), zero(), road));
            }
            for (c, names) in corner_names.iter().enumerate() {
                outputs.push(strut_force(&mech, c, names[3]));
            }
            Ok((mech, outputs))
        }
    }
}

impl<T: Scalar> OutputDef<T> {
    /// An output that is a combination of positions `x`, accelerations `acc` and inputs `u`.
    pub(crate) fn linear(name: &'static str, x: Vec<T>, acc: Vec<T>, u: Vec<T>) -> OutputDef<T> {
        let v = vec![q(0); x.len()];
        OutputDef { name, x, v, acc, xi: vec![], u, strut: None }
    }
}

/// F = b∞ δ̈ + c∞ δ̇ + k∞ δ + C ξ for mount `index` of `mech`, whose inputs it takes (none
/// directly: the body loads reach it through the accelerations).
pub(crate) fn strut_force<T: Scalar>(mech: &Mechanics<T>, index: usize, name: &'static str) -> OutputDef<T> {
    let (m, all) = (&mech.mounts[index], &mech.mounts);
    let scale = |c: &T| m.l.iter().map(|x| x.clone() * c.clone()).collect::<Vec<_>>();
    let mut xi = Vec::new();
    for (i, other) in all.iter().enumerate() {
        if i == index {
            xi.extend(m.model.c.iter().cloned());
        } else {
            xi.extend(std::iter::repeat_n(q(0), other.model.c.len()));
        }
    }
    OutputDef {
        name,
        x: scale(&m.model.poly[0]),
        v: scale(&m.model.poly[1]),
        acc: scale(&m.model.poly[2]),
        xi,
        u: vec![q(0); mech.inputs.len()],
        strut: Some(index),
    }
}
