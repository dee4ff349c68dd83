//! How a rigid body moves: a prescribed velocity (constant or a table
//! against time) or free motion under its weight, an applied load and the
//! soil's reaction.

use crate::scene::{MotionKind, RigidBody};

/// The motion of a rigid body during a run.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub enum Motion {
    /// Constant prescribed velocity (zero: a fixed wall).
    #[default]
    Prescribed,
    /// Prescribed velocity against time: rows `[t, vx, vy]`, strictly
    /// increasing `t` (checked by validation), piecewise linear and held
    /// constant outside the table.
    Table(Vec<[f64; 3]>),
    /// Free: velocity and angular velocity are unknowns of the step.
    Free {
        /// Mass per unit thickness M.
        mass: f64,
        /// Rotational inertia per unit thickness about the centroid, I.
        inertia: f64,
        /// Weight `M g`.
        weight: [f64; 2],
        /// Applied force `F`.
        force: [f64; 2],
        /// Applied moment about the centroid.
        moment: f64,
    },
}

impl Motion {
    /// The motion of a scene's rigid body under gravity `g`.
    pub fn of(b: &RigidBody, gravity: [f64; 2]) -> Motion {
        match (b.motion, &b.velocity_table) {
            (MotionKind::Free, _) => {
                let mass = b.mass.unwrap_or(0.0);
                let area = b.shape.area();
                let inertia = b.inertia.unwrap_or_else(|| {
                    if area > 0.0 {
                        mass / area * b.shape.polar_moment()
                    } else {
                        0.0
                    }
                });
                Motion::Free {
                    mass,
                    inertia,
                    weight: [mass * gravity[0], mass * gravity[1]],
                    force: b.force,
                    moment: b.moment,
                }
            }
            (MotionKind::Prescribed, Some(t)) => Motion::Table(t.clone()),
            (MotionKind::Prescribed, None) => Motion::Prescribed,
        }
    }

    /// Whether the body is free.
    pub fn is_free(&self) -> bool {
        matches!(self, Motion::Free { .. })
    }
}

/// Velocity of a table at time `t`: linear between rows, the first row's
/// velocity before the table and the last row's after it.
pub fn table_velocity(table: &[[f64; 3]], t: f64) -> [f64; 2] {
    let Some(first) = table.first() else {
        return [0.0; 2];
    };
    if t <= first[0] {
        return [first[1], first[2]];
    }
    for w in table.windows(2) {
        let (a, b) = (w[0], w[1]);
        if t <= b[0] {
            let s = (t - a[0]) / (b[0] - a[0]);
            return [a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])];
        }
    }
    let last = table[table.len() - 1];
    [last[1], last[2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_piecewise_linear_and_held_outside() {
        let t = [[0.0, 0.0, -1.0], [1.0, 0.0, -3.0], [3.0, 2.0, -3.0]];
        assert_eq!(table_velocity(&t, -1.0), [0.0, -1.0]);
        assert_eq!(table_velocity(&t, 0.5), [0.0, -2.0]);
        assert_eq!(table_velocity(&t, 2.0), [1.0, -3.0]);
        assert_eq!(table_velocity(&t, 9.0), [2.0, -3.0]);
        assert_eq!(table_velocity(&[], 1.0), [0.0, 0.0]);
    }

    #[test]
    fn shape_inertia_centroid_and_rotation() {
        use crate::scene::Shape;
        let r = Shape::Rectangle {
            min: [1.0, 2.0],
            max: [3.0, 3.0],
        };
        let c = r.centroid();
        assert!((c[0] - 2.0).abs() < 1e-15 && (c[1] - 2.5).abs() < 1e-15);
        // ∫|x − c|² dA = A (w² + h²)/12
        assert!((r.polar_moment() - 2.0 * 5.0 / 12.0).abs() < 1e-14);
        let q = r.rotated(c, std::f64::consts::FRAC_PI_2);
        let (lo, hi) = q.bbox();
        for (a, b) in [(lo, [1.5, 1.5]), (hi, [2.5, 3.5])] {
            assert!(
                (a[0] - b[0]).abs() < 1e-14 && (a[1] - b[1]).abs() < 1e-14,
                "{a:?}"
            );
        }
        let qc = q.centroid();
        assert!((qc[0] - c[0]).abs() < 1e-14 && (qc[1] - c[1]).abs() < 1e-14);
        assert!((q.polar_moment() - r.polar_moment()).abs() < 1e-13);
        let circle = Shape::Circle {
            center: [0.0, 0.0],
            radius: 2.0,
        };
        assert!((circle.polar_moment() - 8.0 * std::f64::consts::PI).abs() < 1e-13);
    }

    /// A fixed wall is still; a constant nonzero velocity never is; a
    /// table is still only once it is zero for good (a gate lifted until
    /// t = 1 s, then held; a table that pauses and moves again is not
    /// still during the pause); a free body always counts as still.
    #[test]
    fn still_from_means_no_more_prescribed_motion() {
        use crate::scene::{Interface, MotionKind, RigidBody, Shape};
        let body = |velocity: [f64; 2], table: Option<Vec<[f64; 3]>>, motion| RigidBody {
            name: "gate".into(),
            shape: Shape::Rectangle {
                min: [0.0, 0.0],
                max: [1.0, 1.0],
            },
            velocity,
            velocity_table: table,
            motion,
            mass: Some(1.0),
            inertia: None,
            force: [0.0, 0.0],
            moment: 0.0,
            angular_velocity: 0.0,
            interface: Interface::Smooth,
        };
        let rigid = |b: RigidBody| crate::rigid::Rigid::new(&b, [0.0, -10.0], 0.01);
        let p = MotionKind::Prescribed;
        assert!(rigid(body([0.0, 0.0], None, p)).still_from(0.0));
        assert!(!rigid(body([0.0, 0.1], None, p)).still_from(5.0));
        let lift = vec![[0.0, 0.0, 0.1], [1.0, 0.0, 0.1], [1.01, 0.0, 0.0]];
        let gate = rigid(body([0.0; 2], Some(lift), p));
        assert!(!gate.still_from(0.5) && !gate.still_from(1.005));
        assert!(gate.still_from(1.01) && gate.still_from(3.0));
        let pause = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.1]];
        let paused = rigid(body([0.0; 2], Some(pause), p));
        assert!(!paused.still_from(0.5) && !paused.still_from(2.5));
        assert!(rigid(body([0.0, 3.0], None, MotionKind::Free)).still_from(0.0));
    }

    #[test]
    fn free_body_advances_and_rotates_about_its_centroid() {
        use crate::scene::{Interface, MotionKind, RigidBody, Shape};
        let b = RigidBody {
            name: "box".into(),
            shape: Shape::Rectangle {
                min: [0.0, 0.0],
                max: [2.0, 1.0],
            },
            velocity: [0.0, 0.0],
            velocity_table: None,
            motion: MotionKind::Free,
            mass: Some(6.0),
            inertia: None,
            force: [1.0, 0.0],
            moment: 0.0,
            angular_velocity: 0.0,
            interface: Interface::Smooth,
        };
        let mut r = crate::rigid::Rigid::new(&b, [0.0, -10.0], 0.1);
        match r.motion {
            Motion::Free {
                mass,
                inertia,
                weight,
                force,
                ..
            } => {
                assert_eq!((mass, weight, force), (6.0, [0.0, -60.0], [1.0, 0.0]));
                // uniform density 3 kg/m² × A(w² + h²)/12 = 3 × 2·5/12
                assert!((inertia - 2.5).abs() < 1e-14);
            }
            _ => panic!("not free"),
        }
        r.advance_free(0.5, [2.0, -1.0], 1.0);
        assert_eq!(r.reference, [2.0, 0.0]);
        assert_eq!(r.displacement, [1.0, -0.5]);
        assert_eq!((r.angle, r.omega, r.velocity), (0.5, 1.0, [2.0, -1.0]));
        let c = r.shape.centroid();
        assert!((c[0] - 2.0).abs() < 1e-14 && c[1].abs() < 1e-14);
        // a point on the body's right edge moves with v + ω × r
        assert_eq!(r.point_velocity([2.0, -1.0], 1.0, [3.0, 0.0]), [2.0, 0.0]);
    }
}
