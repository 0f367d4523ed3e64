//! The paths the driver follows, the ISO 3888-1 cone check and its gates, in course
//! coordinates: `s` along the entry line from the course start (`s = X - course_x0`), `eta`
//! to its left (`eta = Y - course_y0`, negated when the manoeuvre is mirrored).
//!
//! ISO 3888-1 double lane change, vehicle width `b` (`docs/driver.md`, "The ISO 3888-1
//! course", gives the source of every number):
//!
//! | section | length | lane width | lane |
//! |---|---|---|---|
//! | 1 | 15 m | `1.1 b + 0.25` | entry, centred on the entry line |
//! | 2 | 30 m | — | lane change, no cones |
//! | 3 | 25 m | `1.2 b + 0.25` | side lane, `lane_offset` = 3.5 m to the left, read by [`LaneOffsetReading`] |
//! | 4 | 25 m | — | lane change back, no cones |
//! | 5 | 15 m | `1.3 b + 0.25` | exit, its right boundary on section 1's |
//! | 6 | 15 m | `1.3 b + 0.25` | exit continued |
//!
//! The lane-centre path is straight in sections 1, 3, 5–6 and a half cosine in 2 and 4
//! (continuous value and slope; the curvature jumps at the section ends).
//!
//! A gate (the coned lane of section 1, 3 or 5–6) is driven through when, at some sample
//! while the CG is in the lane's stretch of the course, the whole body lies between the
//! lane's boundaries ([`LaneChangeCourse::body_inside`]); a car whose CG leaves the stretch
//! without that has missed the gate, which ISO 3888-1 counts as a failed run whether or not
//! a cone was touched.

/// Section lengths of ISO 3888-1 [m], sections 1 to 6.
pub const SECTION_LENGTHS: [f64; 6] = [15.0, 30.0, 25.0, 25.0, 15.0, 15.0];

/// Start `s` of each section and the course end [m]: 0, 15, 45, 70, 95, 110, 125.
pub const SECTION_STARTS: [f64; 7] = [0.0, 15.0, 45.0, 70.0, 95.0, 110.0, 125.0];

/// One bounded lane of the course, in course coordinates [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lane {
    pub s_start: f64,
    pub s_end: f64,
    /// Right-hand boundary (smaller `eta`).
    pub eta_right: f64,
    /// Left-hand boundary.
    pub eta_left: f64,
}

impl Lane {
    pub fn width(&self) -> f64 {
        self.eta_left - self.eta_right
    }

    pub fn centre(&self) -> f64 {
        0.5 * (self.eta_left + self.eta_right)
    }
}

/// The section number of each gate (the coned lanes of [`LaneChangeCourse::lanes`]).
pub const GATE_SECTIONS: [i32; 3] = [1, 3, 5];

/// Where the lateral offset of section 3 (3.5 m in ISO 3888-1) is measured from and to.
/// The published implementations differ (`docs/driver.md`); FMI enumeration codes are
/// 1-based in this order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LaneOffsetReading {
    /// From section 1's centre line to section 3's near (right-hand) boundary, as Project
    /// Chrono's ISO 3888-1 helper lays the cones: the widest of the three lane changes.
    #[default]
    CentreToNearEdge,
    /// Between the centre lines of sections 1 and 3, as MathWorks' ISO 3888 trajectory.
    CentreLines,
    /// Between the right-hand boundaries of sections 1 and 3 (this project before 2026-12).
    RightBoundaries,
}

impl LaneOffsetReading {
    /// Every reading in code order.
    pub const ALL: [LaneOffsetReading; 3] = [
        LaneOffsetReading::CentreToNearEdge,
        LaneOffsetReading::CentreLines,
        LaneOffsetReading::RightBoundaries,
    ];

    /// The right-hand boundary of section 3 for the lane widths `w1` (section 1, centred
    /// on the entry line) and `w3`, and the offset.
    pub fn section_3_right(self, w1: f64, w3: f64, lane_offset: f64) -> f64 {
        match self {
            LaneOffsetReading::CentreToNearEdge => lane_offset,
            LaneOffsetReading::CentreLines => lane_offset - 0.5 * w3,
            LaneOffsetReading::RightBoundaries => lane_offset - 0.5 * w1,
        }
    }
}

/// The ISO 3888-1 course for a vehicle of a given width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaneChangeCourse {
    /// Section 1, section 3, sections 5–6 (one lane of 30 m).
    pub lanes: [Lane; 3],
}

impl LaneChangeCourse {
    /// The course for vehicle width `b` and the offset of section 3 (3.5 m in the standard)
    /// in the given reading.
    pub fn new(b: f64, lane_offset: f64, reading: LaneOffsetReading) -> Self {
        let w1 = 1.1 * b + 0.25;
        let w3 = 1.2 * b + 0.25;
        let w5 = 1.3 * b + 0.25;
        let right1 = -0.5 * w1;
        let right3 = reading.section_3_right(w1, w3, lane_offset);
        let s = SECTION_STARTS;
        Self {
            lanes: [
                Lane {
                    s_start: s[0],
                    s_end: s[1],
                    eta_right: right1,
                    eta_left: right1 + w1,
                },
                Lane {
                    s_start: s[2],
                    s_end: s[3],
                    eta_right: right3,
                    eta_left: right3 + w3,
                },
                Lane {
                    s_start: s[4],
                    s_end: s[6],
                    eta_right: right1,
                    eta_left: right1 + w5,
                },
            ],
        }
    }

    /// Lane-centre path `eta(s)` and its slope `d eta / d s`. Before the course it is the
    /// entry line, after it the centre of the exit lane.
    pub fn centre(&self, s: f64) -> (f64, f64) {
        let [c1, c3, c5] = self.lanes.map(|l| l.centre());
        let st = SECTION_STARTS;
        let blend = |a: f64, b: f64, s0: f64, s1: f64| {
            let len = s1 - s0;
            let u = (s - s0) / len;
            let (sin, cos) = (std::f64::consts::PI * u).sin_cos();
            (
                a + 0.5 * (b - a) * (1.0 - cos),
                0.5 * (b - a) * std::f64::consts::PI * sin / len,
            )
        };
        if s <= st[1] {
            (c1, 0.0)
        } else if s < st[2] {
            blend(c1, c3, st[1], st[2])
        } else if s <= st[3] {
            (c3, 0.0)
        } else if s < st[4] {
            blend(c3, c5, st[3], st[4])
        } else {
            (c5, 0.0)
        }
    }

    /// Curvature of the lane-centre path at `s` [1/m], positive turning left.
    pub fn curvature(&self, s: f64) -> f64 {
        let [c1, c3, c5] = self.lanes.map(|l| l.centre());
        let st = SECTION_STARTS;
        let bend = |a: f64, b: f64, s0: f64, s1: f64| {
            let k = std::f64::consts::PI / (s1 - s0);
            let (sin, cos) = (k * (s - s0)).sin_cos();
            let slope = 0.5 * (b - a) * k * sin;
            let second = 0.5 * (b - a) * k * k * cos;
            second / (1.0 + slope * slope).powf(1.5)
        };
        if s > st[1] && s < st[2] {
            bend(c1, c3, st[1], st[2])
        } else if s > st[3] && s < st[4] {
            bend(c3, c5, st[3], st[4])
        } else {
            0.0
        }
    }

    /// Signed distance from a point to the lane-centre path, positive when the path lies to
    /// the point's left (first-order perpendicular distance, `(eta_path - eta) / sqrt(1 + slope^2)`).
    pub fn distance_to_path(&self, s: f64, eta: f64) -> f64 {
        let (c, slope) = self.centre(s);
        (c - eta) / (1.0 + slope * slope).sqrt()
    }

    /// Whether a rectangle of `half_length` x `half_width` centred at `(s, eta)` with heading
    /// `psi` touches or crosses any lane boundary (boundaries are taken as continuous rows
    /// of cones along each lane's length).
    pub fn body_hits(&self, s: f64, eta: f64, psi: f64, half_length: f64, half_width: f64) -> bool {
        let body = Body {
            s,
            eta,
            cos: psi.cos(),
            sin: psi.sin(),
            a: half_length,
            b: half_width,
        };
        self.lanes.iter().any(|l| {
            body.touches(l.s_start, l.s_end, l.eta_right)
                || body.touches(l.s_start, l.s_end, l.eta_left)
        })
    }

    /// Whether a rectangle of `half_length` x `half_width` centred at `(s, eta)` with
    /// heading `psi` lies wholly between the boundaries of `lane`, touching neither.
    pub fn body_inside(lane: &Lane, eta: f64, psi: f64, half_length: f64, half_width: f64) -> bool {
        let half_eta = half_length * psi.sin().abs() + half_width * psi.cos().abs();
        eta - half_eta > lane.eta_right && eta + half_eta < lane.eta_left
    }
}

/// A rotated rectangle (the vehicle body).
struct Body {
    s: f64,
    eta: f64,
    cos: f64,
    sin: f64,
    a: f64,
    b: f64,
}

impl Body {
    /// Whether the segment `s0..s1` at height `e` intersects the rectangle: separating-axis
    /// test on the two course axes and the two body axes.
    fn touches(&self, s0: f64, s1: f64, e: f64) -> bool {
        let (c, sn) = (self.cos.abs(), self.sin.abs());
        // Course axes: the rectangle's extents.
        let half_s = self.a * c + self.b * sn;
        let half_eta = self.a * sn + self.b * c;
        if (e - self.eta).abs() > half_eta || s1 < self.s - half_s || s0 > self.s + half_s {
            return false;
        }
        // Body axes: the segment's projections against the half sizes.
        let de = e - self.eta;
        let (d0, d1) = (s0 - self.s, s1 - self.s);
        let along = |ds: f64| ds * self.cos + de * self.sin;
        let across = |ds: f64| -ds * self.sin + de * self.cos;
        let overlaps = |p0: f64, p1: f64, half: f64| p0.min(p1) <= half && p0.max(p1) >= -half;
        overlaps(along(d0), along(d1), self.a) && overlaps(across(d0), across(d1), self.b)
    }
}

/// The ISO 4138 circle: tangent to the entry line at the course start, turning left (in
/// course coordinates), entered from the entry line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    pub radius: f64,
}

impl Circle {
    /// Signed distance from a point to the circle, positive when the circle lies to the
    /// left of a point travelling counter-clockwise (outside the circle).
    pub fn distance_to_circle(&self, s: f64, eta: f64) -> f64 {
        (s).hypot(eta - self.radius) - self.radius
    }

    /// Signed distance to the path: the entry line up to the tangent point (`s <= 0`) unless
    /// the vehicle is already on the circle, the circle otherwise. The two agree at `s = 0`.
    pub fn distance_to_path(&self, s: f64, eta: f64, on_circle: bool) -> f64 {
        if on_circle || s > 0.0 {
            self.distance_to_circle(s, eta)
        } else {
            -eta
        }
    }
}
