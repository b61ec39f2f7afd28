//! Seeded RRT in the horizontal plane with segment collision checks and a turn-radius limit.
//!
//! The tree grows a fixed step D from the nearest node toward a sample. Every
//! new edge is tested as a whole segment against the inflated obstacles with
//! parry3d (a point test would let an edge clip a corner). Consecutive edges
//! must be flyable with turn radius R: the fillet of a turn by Δ needs
//! R·tan(Δ/2) of straight edge on each side, at most half of an edge shared
//! with another turn (all of the edge that ends at the goal). A step toward a
//! sample that would turn too sharply is steered to the sharpest flyable turn
//! instead of being thrown away, which keeps the tree growing in cluttered space.

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector2, Vector3};
use parry3d_f64::query;
use parry3d_f64::shape::{Cylinder, Segment};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

/// RRT parameters.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RrtParams {
    /// Extension step D (m).
    pub step_m: f64,
    /// Turn radius R the path must respect (m): at least the aircraft's minimum turn
    /// radius at cruise (the default is 1.1 x that of the default airframe at 35 m/s).
    pub turn_radius_m: f64,
    /// Samples tried before giving up.
    pub max_iterations: usize,
    /// Probability of sampling the goal itself.
    pub goal_bias: f64,
    /// Samples are drawn in the box around start and goal grown by this (m).
    pub sample_margin_m: f64,
}

impl Default for RrtParams {
    fn default() -> Self {
        Self {
            step_m: 60.0,
            turn_radius_m: 200.0,
            max_iterations: 4000,
            goal_bias: 0.15,
            sample_margin_m: 300.0,
        }
    }
}

/// Why no route could be planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The start lies inside an inflated obstacle.
    #[error("start ({0:.1}, {1:.1}) is inside an inflated obstacle")]
    StartBlocked(f64, f64),
    /// The goal lies inside an inflated obstacle.
    #[error("goal ({0:.1}, {1:.1}) is inside an inflated obstacle")]
    GoalBlocked(f64, f64),
    /// The tree did not reach the goal.
    #[error("no route found after {0} RRT iterations")]
    NoPath(usize),
    /// A start, goal or course is not a finite number.
    #[error("planner input {0} is not finite")]
    NonFinite(&'static str),
    /// A parameter is out of range.
    #[error("planner parameter {name} = {value} is invalid: {why}")]
    BadParam {
        /// Field name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The valid range.
        why: &'static str,
    },
}

/// A vertical cylinder that must not be entered, already inflated.
#[derive(Debug, Clone)]
pub(crate) struct Keepout {
    centre: Vector2<f64>,
    radius: f64,
    top: f64,
    pose: Isometry3<f64>,
    shape: Cylinder,
}

/// Depth below the planning altitude to which keep-out cylinders extend (m):
/// far below any terrain the aircraft flies over.
const KEEPOUT_DEPTH: f64 = 5000.0;

impl Keepout {
    pub(crate) fn new(centre: Vector2<f64>, radius: f64, top: f64) -> Self {
        let half = KEEPOUT_DEPTH / 2.0;
        let up_y = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
        let pose = Isometry3::from_parts(Vector3::new(centre.x, centre.y, top - half).into(), up_y);
        Self { centre, radius, top, pose, shape: Cylinder::new(half, radius) }
    }

    /// The segment a→b (3-D) enters the cylinder.
    pub(crate) fn hits(&self, a: &Point3<f64>, b: &Point3<f64>) -> bool {
        // Cheap 2-D bounding-box rejection first; parry decides the rest.
        let r = self.radius;
        let c = self.centre;
        if a.x.max(b.x) < c.x - r
            || a.x.min(b.x) > c.x + r
            || a.y.max(b.y) < c.y - r
            || a.y.min(b.y) > c.y + r
        {
            return false;
        }
        if a.z.min(b.z) > self.top {
            return false;
        }
        let seg = Segment::new(*a, *b);
        // parry's boolean `intersection_test` misses segment-cylinder overlaps
        // when the segment crosses the axis (a degenerate GJK simplex); the
        // distance query reports ~0 there and is reliable, so test that instead.
        // Segment-cylinder is a support-map pair, which parry always supports.
        query::distance(&Isometry3::identity(), &seg, &self.pose, &self.shape).map_or(true, |d| d < 1e-6)
    }

    pub(crate) fn contains(&self, p: &Point3<f64>) -> bool {
        p.z <= self.top && (p.xy().coords - self.centre).norm() < self.radius
    }

    pub(crate) fn centre(&self) -> Vector2<f64> {
        self.centre
    }

    pub(crate) fn radius(&self) -> f64 {
        self.radius
    }

    pub(crate) fn top(&self) -> f64 {
        self.top
    }
}

struct Node {
    p: Vector2<f64>,
    parent: Option<usize>,
    /// Direction of the edge arriving here (unit); the initial course at the root.
    dir: Vector2<f64>,
}

fn rotate(v: Vector2<f64>, a: f64) -> Vector2<f64> {
    let (s, c) = a.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// Signed angle from `a` to `b` (both unit), in (-π, π].
fn angle_between(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    (a.x * b.y - a.y * b.x).atan2(a.dot(&b))
}

/// A turn by the angle between `d_in` and `d_out` fits in `room` metres of straight edge.
fn turn_fits(d_in: Vector2<f64>, d_out: Vector2<f64>, room: f64, r: f64) -> bool {
    let delta = angle_between(d_in, d_out).abs();
    r * (delta / 2.0).tan() <= room * (1.0 + 1e-9)
}

pub(crate) struct Rrt<'a> {
    pub(crate) params: &'a RrtParams,
    pub(crate) keepouts: &'a [Keepout],
    pub(crate) altitude: f64,
}

impl Rrt<'_> {
    fn at(&self, p: Vector2<f64>) -> Point3<f64> {
        Point3::new(p.x, p.y, self.altitude)
    }

    fn clear(&self, a: Vector2<f64>, b: Vector2<f64>) -> bool {
        let (a, b) = (self.at(a), self.at(b));
        !self.keepouts.iter().any(|k| k.hits(&a, &b))
    }

    /// Plans from `start` flying along `course_dir` (unit) to `goal`; returns the
    /// path including both ends.
    pub(crate) fn plan(
        &self,
        start: Vector2<f64>,
        course_dir: Vector2<f64>,
        goal: Vector2<f64>,
        rng: &mut ChaCha8Rng,
    ) -> Result<Vec<Vector2<f64>>, PlanError> {
        let p = self.params;
        let finite = |v: Vector2<f64>| v.x.is_finite() && v.y.is_finite();
        if !finite(start) {
            return Err(PlanError::NonFinite("start"));
        }
        if !finite(goal) {
            return Err(PlanError::NonFinite("goal"));
        }
        if !finite(course_dir) {
            return Err(PlanError::NonFinite("course"));
        }
        if self.keepouts.iter().any(|k| k.contains(&self.at(start))) {
            return Err(PlanError::StartBlocked(start.x, start.y));
        }
        if self.keepouts.iter().any(|k| k.contains(&self.at(goal))) {
            return Err(PlanError::GoalBlocked(goal.x, goal.y));
        }
        let d = p.step_m;
        let r = p.turn_radius_m;
        let max_turn = 2.0 * (d / (2.0 * r)).atan() * (1.0 - 1e-9);
        let cos_max = max_turn.cos();
        let margin = p.sample_margin_m.max(2.0 * r);
        let lo = start.inf(&goal) - Vector2::repeat(margin);
        let hi = start.sup(&goal) + Vector2::repeat(margin);
        let mut nodes = vec![Node { p: start, parent: None, dir: course_dir }];
        let try_goal = |n: &Node, idx: usize| -> Option<usize> {
            let to_goal = goal - n.p;
            let len = to_goal.norm();
            if len > d || len < 1e-9 {
                return (len < 1e-9).then_some(idx);
            }
            let room = if n.parent.is_some() { (d / 2.0).min(len) } else { len };
            (turn_fits(n.dir, to_goal / len, room, r) && self.clear(n.p, goal)).then_some(idx)
        };
        if let Some(i) = try_goal(&nodes[0], 0) {
            return Ok(self.finish(&nodes, i, goal, course_dir));
        }
        // A straight shot is the common case: try it before growing a tree.
        if let Some(path) = self.direct(start, course_dir, goal) {
            return Ok(path);
        }
        for _ in 0..p.max_iterations {
            let sample = if rng.random::<f64>() < p.goal_bias {
                goal
            } else {
                Vector2::new(rng.random_range(lo.x..=hi.x), rng.random_range(lo.y..=hi.y))
            };
            // Prefer the nearest node that can aim at the sample within one
            // flyable turn; only when none can, steer the nearest one as far as it may.
            let dist2 = |n: &Node| (n.p - sample).norm_squared();
            let reachable = |n: &Node| {
                let w = sample - n.p;
                n.dir.dot(&w) >= cos_max * w.norm()
            };
            let pick = nodes
                .iter()
                .enumerate()
                .filter(|(_, n)| reachable(n))
                .min_by(|a, b| dist2(a.1).total_cmp(&dist2(b.1)))
                .or_else(|| nodes.iter().enumerate().min_by(|a, b| dist2(a.1).total_cmp(&dist2(b.1))));
            let Some((near_idx, near)) = pick else { break };
            let want = sample - near.p;
            if want.norm() < 1e-9 {
                continue;
            }
            let turn = angle_between(near.dir, want.normalize()).clamp(-max_turn, max_turn);
            let dir = rotate(near.dir, turn);
            let new_p = near.p + dir * d;
            if !self.clear(near.p, new_p) {
                continue;
            }
            nodes.push(Node { p: new_p, parent: Some(near_idx), dir });
            let idx = nodes.len() - 1;
            if let Some(i) = nodes.get(idx).and_then(|n| try_goal(n, idx)) {
                return Ok(self.finish(&nodes, i, goal, course_dir));
            }
        }
        Err(PlanError::NoPath(p.max_iterations))
    }

    /// start → goal in one edge, when clear and the initial turn fits.
    fn direct(
        &self,
        start: Vector2<f64>,
        course_dir: Vector2<f64>,
        goal: Vector2<f64>,
    ) -> Option<Vec<Vector2<f64>>> {
        let v = goal - start;
        let len = v.norm();
        (turn_fits(course_dir, v / len, len, self.params.turn_radius_m) && self.clear(start, goal))
            .then(|| vec![start, goal])
    }

    fn finish(
        &self,
        nodes: &[Node],
        last: usize,
        goal: Vector2<f64>,
        course_dir: Vector2<f64>,
    ) -> Vec<Vector2<f64>> {
        let mut path = vec![goal];
        let mut i = Some(last);
        while let Some(k) = i {
            let Some(n) = nodes.get(k) else { break };
            if (n.p - goal).norm() > 1e-9 {
                path.push(n.p);
            }
            i = n.parent;
        }
        path.reverse();
        self.shortcut(&path, course_dir)
    }

    /// Room for the turn at `path[j]` given its neighbours: half of each edge
    /// shared with another turn, all of the edge ending at the goal.
    fn room(
        &self,
        path_len: usize,
        from: Vector2<f64>,
        at: Vector2<f64>,
        to_idx: usize,
        to: Vector2<f64>,
    ) -> f64 {
        let l_in = (at - from).norm();
        let l_out = (to - at).norm();
        let out_room = if to_idx + 1 == path_len { l_out } else { l_out / 2.0 };
        (l_in / 2.0).min(out_room)
    }

    /// Greedy shortcutting: from each kept node jump to the farthest later node
    /// whose edge is clear and whose turns at both ends still fit. The original
    /// next edge is always a valid fallback, so the result stays flyable.
    fn shortcut(&self, path: &[Vector2<f64>], course_dir: Vector2<f64>) -> Vec<Vector2<f64>> {
        let r = self.params.turn_radius_m;
        let n = path.len();
        let (Some(&first), Some(&last)) = (path.first(), path.last()) else { return path.to_vec() };
        let mut out = vec![first];
        let mut i = 0;
        let mut prev: Option<Vector2<f64>> = None;
        while i + 1 < n {
            let pi = path.get(i).copied().unwrap_or(last);
            let mut chosen = i + 1;
            for j in (i + 2..n).rev() {
                let Some(&pj) = path.get(j) else { continue };
                let edge = pj - pi;
                let len = edge.norm();
                if len < 1e-9 || !self.clear(pi, pj) {
                    continue;
                }
                let dir = edge / len;
                let end_room = if j + 1 == n { len } else { len / 2.0 };
                let turn_i_ok = match prev {
                    None => turn_fits(course_dir, dir, end_room, r),
                    Some(pp) => turn_fits((pi - pp).normalize(), dir, self.room(n, pp, pi, j, pj), r),
                };
                let turn_j_ok = match path.get(j + 1) {
                    None => true,
                    Some(&pn) => {
                        let out = pn - pj;
                        turn_fits(dir, out.normalize(), self.room(n, pi, pj, j + 1, pn), r)
                    }
                };
                if turn_i_ok && turn_j_ok {
                    chosen = j;
                    break;
                }
            }
            prev = Some(pi);
            i = chosen;
            out.push(path.get(i).copied().unwrap_or(last));
        }
        out
    }
}
