//! An independent integrator of MODEL.md §8, the reference of issue 18's 3-D cargo, written
//! from the physics page alone (no code of the crate is used or copied).
//!
//! Particles move in the mount frame B relative to the mount point P:
//!
//!   m ρ̈ = −m [f_B + α_B × ρ + ω_B × (ω_B × ρ) + 2 ω_B × ρ̇] + Σ F,
//!
//! with springs and dampers on vector differences (`K = diag(k_t, k_t, k)`), plane contacts
//! (floor `z = 0`, lid, four walls) with MODEL.md §3's laws on each plane's gap (the distance
//! inside the box), a lumped shelf mass along the plane's normal only, restitution with the
//! rest speed, and the elasto-plastic bristle friction of §8 in each plane's tangent plane.
//! The hull motion is a table in hull axes (one row: constant), interpolated linearly and
//! carried to the mount by `f_P = f + α × r_P + ω × (ω × r_P)`, then into B.
//!
//! The method: classic fourth-order Runge–Kutta at a fixed small step (default 1 µs), landing
//! on every table sample. A single RK4 step of any length from a step's start is the dense
//! output: a plane crossing is bracketed at a step's end and located by bisection on that
//! step length to the last representable time, so the state at an event is an RK4 state on
//! the crossed side of the plane. Resets follow §3: a touchdown enters contact, jumps only
//! the normal velocity, resets the bristle, and is followed by a lift-off at the same
//! instant when the gap opens at once; a lift-off changes no velocity. Crossings found at one
//! instant are applied in contact order. Extremes of the outputs are taken at every step end
//! and on both sides of every event.
//!
//! Deliberately absent: flexible shelves and modal structures (§8 puts the floor's normal on
//! them; these cases use rigid planes), and the `settled` start (the tests write their
//! starts from closed forms).

/// A vector in B (or in hull axes, where said).
pub type Vec3 = [f64; 3];

fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn scaled(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

fn sum(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// One of a box's planes, with its position in B (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Plane {
    /// `z = 0`, the gap `z`.
    Floor,
    /// `z = z_lid`, the gap `z_lid − z`.
    Lid(f64),
    /// `x = x_lo`, the gap `x − x_lo`.
    XLo(f64),
    /// `x = x_hi`, the gap `x_hi − x`.
    XHi(f64),
    /// `y = y_lo`, the gap `y − y_lo`.
    YLo(f64),
    /// `y = y_hi`, the gap `y_hi − y`.
    YHi(f64),
}

impl Plane {
    /// The axis of B the plane's normal is along.
    pub fn axis(self) -> usize {
        match self {
            Plane::XLo(_) | Plane::XHi(_) => 0,
            Plane::YLo(_) | Plane::YHi(_) => 1,
            Plane::Floor | Plane::Lid(_) => 2,
        }
    }

    /// `+1` when the normal into the box is along `+axis`, `−1` against it.
    pub fn sign(self) -> f64 {
        match self {
            Plane::Floor | Plane::XLo(_) | Plane::YLo(_) => 1.0,
            Plane::Lid(_) | Plane::XHi(_) | Plane::YHi(_) => -1.0,
        }
    }

    fn position(self) -> f64 {
        match self {
            Plane::Floor => 0.0,
            Plane::Lid(p) | Plane::XLo(p) | Plane::XHi(p) | Plane::YLo(p) | Plane::YHi(p) => p,
        }
    }

    /// The gap of a point at `r`: its distance inside the box from the plane.
    pub fn gap(self, r: Vec3) -> f64 {
        self.sign() * (r[self.axis()] - self.position())
    }

    /// The two axes of the plane's tangent plane, in increasing order.
    pub fn tangents(self) -> [usize; 2] {
        match self.axis() {
            0 => [1, 2],
            1 => [0, 2],
            _ => [0, 1],
        }
    }
}

/// The contact force law (MODEL.md §3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Law {
    /// `F = −k g + max(0, −c ġ)`, the paper's.
    CompressionOnly,
    /// `F = max(0, −k g − c ġ)`.
    Clipped,
    /// `F = −k g − c ġ`.
    Linear,
}

/// The bristle friction of a contact (MODEL.md §8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction {
    /// The friction coefficient μ.
    pub mu: f64,
    /// The presliding displacement `z_max`, m.
    pub presliding: f64,
    /// The breakaway displacement `z_ba`, m.
    pub breakaway: f64,
    /// The bristle damping time τ, s.
    pub tau: f64,
}

impl Friction {
    /// μ with `presliding` and the defaults: `z_ba = 0.9 z_max`, `τ = 0`.
    pub fn coulomb(mu: f64, presliding: f64) -> Friction {
        Friction { mu, presliding, breakaway: 0.9 * presliding, tau: 0.0 }
    }

    /// The plastic fraction α(|z_b|).
    pub fn plastic_fraction(&self, size: f64) -> f64 {
        let (z_max, z_ba) = (self.presliding, self.breakaway);
        if size <= z_ba {
            0.0
        } else if size >= z_max {
            1.0
        } else {
            0.5 + 0.5 * (std::f64::consts::PI * (size - 0.5 * (z_max + z_ba)) / (z_max - z_ba)).sin()
        }
    }

    /// The bristle's rate `ż_b` and the friction force `F_t` on the particle, from the
    /// deflection `z`, the tangential velocity `v` and the normal force `normal` (≥ 0).
    pub fn law(&self, z: [f64; 2], v: [f64; 2], normal: f64) -> ([f64; 2], [f64; 2]) {
        let size = z[0].hypot(z[1]);
        let alpha = self.plastic_fraction(size);
        let mut rate = v;
        if size > 0.0 && alpha > 0.0 {
            let loading = (v[0] * z[0] + v[1] * z[1]) / size;
            let flow = alpha * loading.max(0.0) / self.presliding;
            rate = [v[0] - flow * z[0], v[1] - flow * z[1]];
        }
        let arg = [
            (z[0] + self.tau * (1.0 - alpha) * rate[0]) / self.presliding,
            (z[1] + self.tau * (1.0 - alpha) * rate[1]) / self.presliding,
        ];
        let clip = arg[0].hypot(arg[1]).max(1.0);
        (rate, [-self.mu * normal * arg[0] / clip, -self.mu * normal * arg[1] / clip])
    }
}

/// A contact of one particle with one plane.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// The name events and outputs use: `floor`, `sides.y_hi`, `top`.
    pub name: String,
    pub particle: usize,
    pub plane: Plane,
    pub stiffness: f64,
    pub damping: f64,
    pub law: Law,
    /// The lumped mass `m_s` that rides with the particle along the normal in contact, kg.
    pub shelf_mass: f64,
    pub restitution: f64,
    pub rest_speed: f64,
    pub friction: Option<Friction>,
}

impl Contact {
    /// A compression-only contact with no lumped mass, restitution 0, rest speed 1 mm/s.
    pub fn new(name: &str, particle: usize, plane: Plane, stiffness: f64, damping: f64) -> Contact {
        Contact {
            name: name.to_string(),
            particle,
            plane,
            stiffness,
            damping,
            law: Law::CompressionOnly,
            shelf_mass: 0.0,
            restitution: 0.0,
            rest_speed: 1e-3,
            friction: None,
        }
    }

    /// The four wall contacts `NAME.x_lo` .. `NAME.y_hi` of one particle, alike.
    pub fn walls(name: &str, particle: usize, x: (f64, f64), y: (f64, f64), k: f64, c: f64) -> Vec<Contact> {
        let planes = [
            ("x_lo", Plane::XLo(x.0)),
            ("x_hi", Plane::XHi(x.1)),
            ("y_lo", Plane::YLo(y.0)),
            ("y_hi", Plane::YHi(y.1)),
        ];
        planes
            .iter()
            .map(|(side, plane)| Contact::new(&format!("{name}.{side}"), particle, *plane, k, c))
            .collect()
    }

    /// The normal force `F_c` at gap `g` and gap rate `rate`, in contact.
    pub fn force(&self, g: f64, rate: f64) -> f64 {
        let (k, c) = (self.stiffness, self.damping);
        match self.law {
            Law::CompressionOnly => -k * g + (-c * rate).max(0.0),
            Law::Clipped => (-k * g - c * rate).max(0.0),
            Law::Linear => -k * g - c * rate,
        }
    }
}

/// A spring or damper between particles `a` and `b`: `(axial, lateral)` along e3 and across.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    pub a: usize,
    pub b: usize,
    pub axial: f64,
    pub lateral: f64,
}

/// A cargo: particles, links, plane contacts.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Cargo {
    pub masses: Vec<f64>,
    pub springs: Vec<Link>,
    pub dampers: Vec<Link>,
    pub contacts: Vec<Contact>,
}

/// A mount: the point `at` and the frame B from `normal` and `forward` (hull axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mount {
    pub at: Vec3,
    /// The rows of B's axes `e1, e2, e3` in hull axes.
    pub axes: [Vec3; 3],
}

impl Mount {
    /// MODEL.md §7's frame: `e3` the unit normal, `e1` the forward direction less its `e3`
    /// part, normalised, `e2 = e3 × e1`.
    pub fn new(at: Vec3, normal: Vec3, forward: Vec3) -> Mount {
        let e3 = scaled(normal, 1.0 / dot(normal, normal).sqrt());
        let along = sum(forward, scaled(e3, -dot(forward, e3)));
        let e1 = scaled(along, 1.0 / dot(along, along).sqrt());
        Mount { at, axes: [e1, cross(e3, e1), e3] }
    }

    fn in_frame(&self, v: Vec3) -> Vec3 {
        [dot(self.axes[0], v), dot(self.axes[1], v), dot(self.axes[2], v)]
    }
}

/// The hull motion at one instant in B: specific force at P, angular velocity, acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub f: Vec3,
    pub omega: Vec3,
    pub alpha: Vec3,
}

/// The prescribed hull motion: rows `(f, ω, α)` in hull axes at strictly increasing times,
/// linear between them and clamped outside, seen at a mount.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    pub mount: Mount,
    pub times: Vec<f64>,
    pub rows: Vec<[f64; 9]>,
}

impl Motion {
    /// A constant motion given directly in B (a mount at P = origin with B = hull axes).
    pub fn constant(f: Vec3, omega: Vec3, alpha: Vec3) -> Motion {
        let row = [f[0], f[1], f[2], omega[0], omega[1], omega[2], alpha[0], alpha[1], alpha[2]];
        Motion {
            mount: Mount::new([0.0; 3], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
            times: vec![0.0],
            rows: vec![row],
        }
    }

    /// A hull at rest under gravity `g` seen at `mount`.
    pub fn stationary(g: f64, mount: Mount) -> Motion {
        Motion { mount, times: vec![0.0], rows: vec![[0.0, 0.0, g, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]] }
    }

    fn hull_row(&self, t: f64) -> [f64; 9] {
        let last = self.times.len() - 1;
        if t <= self.times[0] {
            return self.rows[0];
        }
        if t >= self.times[last] {
            return self.rows[last];
        }
        let i = self.times.partition_point(|&s| s <= t) - 1;
        let w = (t - self.times[i]) / (self.times[i + 1] - self.times[i]);
        std::array::from_fn(|c| self.rows[i][c] + w * (self.rows[i + 1][c] - self.rows[i][c]))
    }

    /// The motion in B at `t`.
    pub fn at(&self, t: f64) -> Frame {
        let row = self.hull_row(t);
        let (f, omega, alpha) =
            ([row[0], row[1], row[2]], [row[3], row[4], row[5]], [row[6], row[7], row[8]]);
        let r = self.mount.at;
        let at_point = sum(sum(f, cross(alpha, r)), cross(omega, cross(omega, r)));
        Frame {
            f: self.mount.in_frame(at_point),
            omega: self.mount.in_frame(omega),
            alpha: self.mount.in_frame(alpha),
        }
    }
}

/// What a crossing was.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Touchdown,
    LiftOff,
}

/// One event: when, which contact, what, and the particle's velocity component along the
/// plane's axis just before and after.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    pub time: f64,
    pub contact: usize,
    pub kind: Kind,
    pub velocity: (f64, f64),
}

/// A quantity of the solution.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    /// Particle, axis: a coordinate of ρ, m.
    Position(usize, usize),
    /// Particle, axis: a component of ρ̇, m/s.
    Velocity(usize, usize),
    /// The sum of these contacts' normal forces, N (0 for a free one).
    Force(Vec<usize>),
    /// A contact's `|F_t|`, N.
    Friction(usize),
    /// A contact's bristle deflection, component 0 or 1 of its tangent plane, m.
    Bristle(usize, usize),
}

/// The largest and smallest value of an output, with when: `(t, value)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremes {
    pub max: (f64, f64),
    pub min: (f64, f64),
}

impl Extremes {
    fn new(t: f64, value: f64) -> Extremes {
        Extremes { max: (t, value), min: (t, value) }
    }

    fn add(&mut self, t: f64, value: f64) {
        if value > self.max.1 {
            self.max = (t, value);
        }
        if value < self.min.1 {
            self.min = (t, value);
        }
    }
}

/// The state of the hybrid system: continuous `y` and, per contact, whether it is in contact.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// `[ρ_0, .., ρ_n−1, ρ̇_0, .., ρ̇_n−1, z_b of each frictional contact (2 each)]`.
    pub y: Vec<f64>,
    pub in_contact: Vec<bool>,
}

/// A start: every particle's position and velocity in B, which contacts are closed, and the
/// bristles of the frictional ones (tangent-plane components, in contact order).
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    pub positions: Vec<Vec3>,
    pub velocities: Vec<Vec3>,
    pub in_contact: Vec<bool>,
    pub bristles: Vec<[f64; 2]>,
}

impl Start {
    /// `drop(h)` at `(x0, y0)`: every particle at `(x0, y0, h)` at rest, all free, bristles 0.
    pub fn drop(cargo: &Cargo, (x0, y0): (f64, f64), h: f64) -> Start {
        let n = cargo.masses.len();
        let frictional = cargo.contacts.iter().filter(|c| c.friction.is_some()).count();
        Start {
            positions: vec![[x0, y0, h]; n],
            velocities: vec![[0.0; 3]; n],
            in_contact: vec![false; cargo.contacts.len()],
            bristles: vec![[0.0; 2]; frictional],
        }
    }
}

/// The reference's result.
#[derive(Debug, Clone)]
pub struct Solution {
    pub events: Vec<Event>,
    /// At each requested sample time, the state (the one after an event at that instant).
    pub samples: Vec<(f64, State)>,
    /// Per output, over the continuous solution.
    pub extremes: Vec<Extremes>,
    pub end: State,
    pub steps: usize,
}

/// A scenario for the reference: cargo, motion, start, outputs, and how to integrate.
#[derive(Debug, Clone)]
pub struct Reference {
    pub cargo: Cargo,
    pub motion: Motion,
    pub start: Start,
    pub outputs: Vec<Output>,
    pub until: f64,
    /// The RK4 step, s.
    pub step: f64,
    /// Sample times, increasing, in `[0, until]`.
    pub sample_times: Vec<f64>,
    /// Whether the frame's rotation acts on the particles (the Euler, centripetal and
    /// Coriolis terms); off only to show that a case depends on them. The specific force at P
    /// keeps its transport terms either way.
    pub rotating: bool,
}

impl Reference {
    fn n(&self) -> usize {
        self.cargo.masses.len()
    }

    /// The index of contact `c`'s first bristle state, when it has friction.
    fn bristle_index(&self, c: usize) -> Option<usize> {
        self.cargo.contacts[c].friction?;
        let before = self.cargo.contacts[..c].iter().filter(|k| k.friction.is_some()).count();
        Some(6 * self.n() + 2 * before)
    }

    /// The contact's index by name.
    pub fn contact(&self, name: &str) -> usize {
        self.cargo.contacts.iter().position(|c| c.name == name).unwrap_or_else(|| panic!("no contact {name}"))
    }

    /// The start as a state.
    pub fn initial(&self) -> State {
        let mut y = Vec::new();
        self.start.positions.iter().for_each(|p| y.extend_from_slice(p));
        self.start.velocities.iter().for_each(|v| y.extend_from_slice(v));
        self.start.bristles.iter().for_each(|z| y.extend_from_slice(z));
        State { y, in_contact: self.start.in_contact.clone() }
    }

    /// Particle `i`'s position in `y`.
    pub fn position(&self, y: &[f64], i: usize) -> Vec3 {
        [y[3 * i], y[3 * i + 1], y[3 * i + 2]]
    }

    /// Particle `i`'s velocity in `y`.
    pub fn velocity(&self, y: &[f64], i: usize) -> Vec3 {
        let o = 3 * (self.n() + i);
        [y[o], y[o + 1], y[o + 2]]
    }

    /// Contact `c`'s gap in `y`.
    pub fn gap(&self, y: &[f64], c: usize) -> f64 {
        let contact = &self.cargo.contacts[c];
        contact.plane.gap(self.position(y, contact.particle))
    }

    /// Contact `c`'s normal force `F_c` and friction force `F_t` (tangent components) in a
    /// state, with the bristle's rate; all zero when free.
    pub fn contact_forces(&self, y: &[f64], in_contact: &[bool], c: usize) -> (f64, [f64; 2], [f64; 2]) {
        if !in_contact[c] {
            return (0.0, [0.0; 2], [0.0; 2]);
        }
        let contact = &self.cargo.contacts[c];
        let (plane, v) = (contact.plane, self.velocity(y, contact.particle));
        let normal_force = contact.force(self.gap(y, c), plane.sign() * v[plane.axis()]);
        let (Some(friction), Some(zi)) = (contact.friction, self.bristle_index(c)) else {
            return (normal_force, [0.0; 2], [0.0; 2]);
        };
        let [t1, t2] = plane.tangents();
        let (rate, force) = friction.law([y[zi], y[zi + 1]], [v[t1], v[t2]], normal_force.max(0.0));
        (normal_force, force, rate)
    }

    /// The right-hand side `ẏ` at `t` in the mode `in_contact`.
    pub fn derivative(&self, t: f64, y: &[f64], in_contact: &[bool], dy: &mut [f64]) {
        let n = self.n();
        let mut frame = self.motion.at(t);
        if !self.rotating {
            (frame.omega, frame.alpha) = ([0.0; 3], [0.0; 3]);
        }
        let mut force = vec![[0.0; 3]; n];
        let mut lumped = vec![[0.0; 3]; n];
        let stiffness = |l: &Link, axis: usize| if axis == 2 { l.axial } else { l.lateral };
        for (links, offset) in [(&self.cargo.springs, 0), (&self.cargo.dampers, 3 * n)] {
            for link in links.iter() {
                for axis in 0..3 {
                    let stretch = y[offset + 3 * link.b + axis] - y[offset + 3 * link.a + axis];
                    let pull = stiffness(link, axis) * stretch;
                    force[link.a][axis] += pull;
                    force[link.b][axis] -= pull;
                }
            }
        }
        dy[6 * n..].fill(0.0);
        for (c, contact) in self.cargo.contacts.iter().enumerate() {
            if !in_contact[c] {
                continue;
            }
            let (normal_force, friction, rate) = self.contact_forces(y, in_contact, c);
            let (p, plane) = (contact.particle, contact.plane);
            force[p][plane.axis()] += plane.sign() * normal_force;
            lumped[p][plane.axis()] += contact.shelf_mass;
            let [t1, t2] = plane.tangents();
            force[p][t1] += friction[0];
            force[p][t2] += friction[1];
            if let Some(zi) = self.bristle_index(c) {
                dy[zi] = rate[0];
                dy[zi + 1] = rate[1];
            }
        }
        for i in 0..n {
            let (r, v) = (self.position(y, i), self.velocity(y, i));
            let inertial = sum(
                sum(frame.f, cross(frame.alpha, r)),
                sum(cross(frame.omega, cross(frame.omega, r)), scaled(cross(frame.omega, v), 2.0)),
            );
            for axis in 0..3 {
                dy[3 * i + axis] = v[axis];
                dy[3 * (n + i) + axis] =
                    -inertial[axis] + force[i][axis] / (self.cargo.masses[i] + lumped[i][axis]);
            }
        }
    }

    /// One classic RK4 step of length `h` from `(t, y)` in mode `in_contact`.
    pub fn rk4(&self, t: f64, y: &[f64], h: f64, in_contact: &[bool]) -> Vec<f64> {
        let len = y.len();
        let (mut k1, mut k2, mut k3, mut k4) =
            (vec![0.0; len], vec![0.0; len], vec![0.0; len], vec![0.0; len]);
        let stage = |k: &[f64], s: f64| -> Vec<f64> { y.iter().zip(k).map(|(a, b)| a + s * b).collect() };
        self.derivative(t, y, in_contact, &mut k1);
        self.derivative(t + 0.5 * h, &stage(&k1, 0.5 * h), in_contact, &mut k2);
        self.derivative(t + 0.5 * h, &stage(&k2, 0.5 * h), in_contact, &mut k3);
        self.derivative(t + h, &stage(&k3, h), in_contact, &mut k4);
        (0..len).map(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])).collect()
    }

    /// Output `o` in a state.
    pub fn output(&self, o: &Output, y: &[f64], in_contact: &[bool]) -> f64 {
        match o {
            Output::Position(i, axis) => self.position(y, *i)[*axis],
            Output::Velocity(i, axis) => self.velocity(y, *i)[*axis],
            Output::Force(contacts) => {
                contacts.iter().map(|&c| self.contact_forces(y, in_contact, c).0).sum()
            }
            Output::Friction(c) => {
                let f = self.contact_forces(y, in_contact, *c).1;
                f[0].hypot(f[1])
            }
            Output::Bristle(c, k) => self.bristle_index(*c).map_or(0.0, |zi| y[zi + k]),
        }
    }

    /// Whether contact `c` has crossed its plane in `y` for its mode: a free contact whose
    /// gap is negative, or a closed one whose gap is not.
    fn crossed(&self, y: &[f64], in_contact: &[bool], c: usize) -> bool {
        let g = self.gap(y, c);
        if in_contact[c] { g >= 0.0 } else { g < 0.0 }
    }

    /// Applies contact `c`'s crossing at `t` to `state`, recording the events.
    fn reset(&self, t: f64, state: &mut State, c: usize, events: &mut Vec<Event>) {
        let contact = &self.cargo.contacts[c];
        let (plane, n) = (contact.plane, self.n());
        let vi = 3 * (n + contact.particle) + plane.axis();
        let before = state.y[vi];
        if state.in_contact[c] {
            state.in_contact[c] = false;
            events.push(Event { time: t, contact: c, kind: Kind::LiftOff, velocity: (before, before) });
            return;
        }
        let (m, m_s) = (self.cargo.masses[contact.particle], contact.shelf_mass);
        let approach = plane.sign() * before;
        let e =
            if contact.restitution * approach.abs() < contact.rest_speed { 0.0 } else { contact.restitution };
        let after = (m - e * m_s) / (m + m_s) * approach;
        state.y[vi] = plane.sign() * after;
        state.in_contact[c] = true;
        if let Some(zi) = self.bristle_index(c) {
            state.y[zi] = 0.0;
            state.y[zi + 1] = 0.0;
        }
        events.push(Event { time: t, contact: c, kind: Kind::Touchdown, velocity: (before, state.y[vi]) });
        // A gap that opens at once: the rebound's lift-off at the same instant.
        let mut dy = vec![0.0; state.y.len()];
        self.derivative(t, &state.y, &state.in_contact, &mut dy);
        let opening = if after != 0.0 { after } else { plane.sign() * dy[vi] };
        if opening > 0.0 {
            state.in_contact[c] = false;
            events.push(Event {
                time: t,
                contact: c,
                kind: Kind::LiftOff,
                velocity: (state.y[vi], state.y[vi]),
            });
        }
    }

    fn add_extremes(&self, extremes: &mut Vec<Extremes>, t: f64, state: &State) {
        for (k, o) in self.outputs.iter().enumerate() {
            let value = self.output(o, &state.y, &state.in_contact);
            match extremes.get_mut(k) {
                Some(e) => e.add(t, value),
                None => extremes.push(Extremes::new(t, value)),
            }
        }
    }

    /// Integrates from the start to `until`.
    pub fn solve(&self) -> Solution {
        let mut state = self.initial();
        let (mut t, mut steps) = (0.0, 0);
        let mut events = Vec::new();
        let mut samples = Vec::with_capacity(self.sample_times.len());
        let mut extremes = Vec::new();
        self.add_extremes(&mut extremes, t, &state);
        let mut next_sample = 0;
        let mut next_break = self.motion.times.partition_point(|&s| s <= t);
        let mut fresh = vec![false; self.cargo.contacts.len()];
        loop {
            // Crossings already made at this instant (the one located, a corner, a start
            // across a plane). A contact reset here is not looked at again at this instant:
            // a rebound leaves its gap still closed by a rounding, and opening.
            for (c, done) in fresh.iter_mut().enumerate() {
                if !*done && self.crossed(&state.y, &state.in_contact, c) {
                    self.reset(t, &mut state, c, &mut events);
                    self.add_extremes(&mut extremes, t, &state);
                    *done = true;
                }
            }
            fresh.fill(false);
            while next_sample < self.sample_times.len() && self.sample_times[next_sample] <= t {
                samples.push((t, state.clone()));
                next_sample += 1;
            }
            if t >= self.until {
                break;
            }
            while next_break < self.motion.times.len() && self.motion.times[next_break] <= t {
                next_break += 1;
            }
            let mut t_end = (t + self.step).min(self.until);
            if let Some(&b) = self.motion.times.get(next_break) {
                t_end = t_end.min(b);
            }
            let h = t_end - t;
            let mut y_end = self.rk4(t, &state.y, h, &state.in_contact);
            steps += 1;
            // The earliest crossing in the step, by bisection on the step length.
            let mut first: Option<(f64, usize)> = None;
            for c in 0..self.cargo.contacts.len() {
                if !self.crossed(&y_end, &state.in_contact, c) {
                    continue;
                }
                let (mut lo, mut hi) = (0.0, h);
                loop {
                    let mid = 0.5 * (lo + hi);
                    if mid <= lo || mid >= hi || t + mid <= t + lo || t + mid >= t + hi {
                        break;
                    }
                    let y_mid = self.rk4(t, &state.y, mid, &state.in_contact);
                    if self.crossed(&y_mid, &state.in_contact, c) { hi = mid } else { lo = mid }
                }
                if first.is_none_or(|(best, _)| hi < best) {
                    first = Some((hi, c));
                }
            }
            let advance = first.map_or(h, |(hi, _)| hi);
            if let Some((hi, _)) = first {
                y_end = self.rk4(t, &state.y, hi, &state.in_contact);
            }
            // Samples inside the step, from the step's own dense output.
            while next_sample < self.sample_times.len() && self.sample_times[next_sample] < t + advance {
                let ts = self.sample_times[next_sample];
                let y_s = self.rk4(t, &state.y, ts - t, &state.in_contact);
                samples.push((ts, State { y: y_s, in_contact: state.in_contact.clone() }));
                next_sample += 1;
            }
            t = if first.is_some() { t + advance } else { t_end };
            state.y = y_end;
            self.add_extremes(&mut extremes, t, &state);
        }
        Solution { events, samples, extremes, end: state, steps }
    }

    /// The values of output `o` at the solution's samples.
    pub fn series(&self, solution: &Solution, o: &Output) -> Vec<f64> {
        solution.samples.iter().map(|(_, s)| self.output(o, &s.y, &s.in_contact)).collect()
    }

    /// The mechanical energy under a constant `f_B` without rotation and without lumped
    /// masses: kinetic, the work of `f_B`, the springs' and the closed contacts' spring
    /// energy. Not counted: the bristles'.
    pub fn energy(&self, state: &State) -> f64 {
        let f = self.motion.at(0.0).f;
        let y = &state.y;
        let mut total = 0.0;
        for (i, m) in self.cargo.masses.iter().enumerate() {
            let (r, v) = (self.position(y, i), self.velocity(y, i));
            total += 0.5 * m * dot(v, v) + m * dot(f, r);
        }
        for link in &self.cargo.springs {
            let (a, b) = (self.position(y, link.a), self.position(y, link.b));
            let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            total += 0.5 * (link.lateral * (d[0] * d[0] + d[1] * d[1]) + link.axial * d[2] * d[2]);
        }
        for (c, contact) in self.cargo.contacts.iter().enumerate() {
            if state.in_contact[c] {
                total += 0.5 * contact.stiffness * self.gap(y, c).powi(2);
            }
        }
        total
    }
}
