//! Random small scenarios for the property tests, built as TOML text so that
//! they go through the planner's own loader and validation.

use proptest::prelude::*;
use std::fmt::Write;

#[derive(Clone, Debug)]
pub enum ShapeSpec {
    Rect { min: (f64, f64), max: (f64, f64) },
    Circle { c: (f64, f64), r: f64 },
    Polygon(Vec<(f64, f64)>),
    Cells(Vec<(u32, u32)>),
}

#[derive(Clone, Debug)]
pub struct WeatherSpec {
    pub shape: ShapeSpec,
    pub velocity: (f64, f64),
    pub margin: f64,
}

#[derive(Clone, Debug)]
pub enum TrafficSpec {
    Linear { pos: (f64, f64), vel: (f64, f64) },
    Track(Vec<(f64, f64, f64)>),
}

/// A traffic draw, before it is placed relative to the route.
#[derive(Clone, Debug)]
pub enum TrafficGen {
    Free(TrafficSpec),
    Intercept {
        u: f64,
        jitter: (f64, f64),
        /// Arrival time at the point, as a multiple of the straight-line time.
        slack: f64,
        vel: (f64, f64),
        /// A two-point track from `before` s before to `after` s after.
        track: Option<(f64, f64)>,
    },
}

/// A random scenario, shown (by `Debug`, in proptest's failure reports) as
/// the TOML text the planner reads.
#[derive(Clone)]
pub struct Spec {
    pub cols: u32,
    pub rows: u32,
    pub cell: f64,
    pub start: (f64, f64),
    pub goal: (f64, f64),
    pub speed_kt: f64,
    pub initial_heading: Option<f64>,
    pub amax: f64,
    pub dmax: Option<f64>,
    pub sep: f64,
    pub turn_weight: f64,
    pub deviation_weight: f64,
    pub neighborhood: u32,
    pub time_slots: u32,
    pub time_step_s: Option<f64>,
    /// Map layer, row-major from the south: 0 free, 1 `#`, 2 `~`.
    pub map: Vec<u8>,
    pub areas: Vec<(&'static str, ShapeSpec)>,
    pub weather: Vec<WeatherSpec>,
    pub traffic: Vec<TrafficSpec>,
}

fn f(x: f64) -> String {
    format!("{x:?}")
}

fn pt(q: (f64, f64)) -> String {
    format!("[{}, {}]", f(q.0), f(q.1))
}

fn shape_toml(s: &ShapeSpec) -> String {
    match s {
        ShapeSpec::Rect { min, max } => {
            format!("rect = {{ min = {}, max = {} }}", pt(*min), pt(*max))
        }
        ShapeSpec::Circle { c, r } => {
            format!("circle = {{ center = {}, radius_nmi = {} }}", pt(*c), f(*r))
        }
        ShapeSpec::Polygon(v) => format!(
            "polygon = [{}]",
            v.iter().map(|q| pt(*q)).collect::<Vec<_>>().join(", ")
        ),
        ShapeSpec::Cells(v) => format!(
            "cells = [{}]",
            v.iter()
                .map(|c| format!("[{}, {}]", c.0, c.1))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

impl std::fmt::Debug for Spec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "\n{}", self.to_toml())
    }
}

impl Spec {
    /// The cell a gate falls in (only used to keep map cells off the gates;
    /// the scenario loader decides the real snapping).
    fn gate_cell(&self, q: (f64, f64)) -> (u32, u32) {
        let c = ((q.0 / self.cell).floor() as u32).min(self.cols - 1);
        let r = ((q.1 / self.cell).floor() as u32).min(self.rows - 1);
        (c, r)
    }

    /// The centre of a gate's cell (for placing things near the route).
    fn gate_centre(&self, q: (f64, f64)) -> (f64, f64) {
        let (c, r) = self.gate_cell(q);
        ((c as f64 + 0.5) * self.cell, (r as f64 + 0.5) * self.cell)
    }

    /// Puts an obstacle across the direct line, at its midpoint (rounded to
    /// a multiple of 0.5) plus `offset`: a square of half-side `size`, or a
    /// circle of radius `size`.
    fn place_blocker(&mut self, b: Option<(bool, f64, (f64, f64))>) {
        let Some((square, size, off)) = b else { return };
        let (a, g) = (self.gate_centre(self.start), self.gate_centre(self.goal));
        let round = |x: f64| (x * 2.0).round() / 2.0;
        let c = (
            round((a.0 + g.0) / 2.0) + off.0,
            round((a.1 + g.1) / 2.0) + off.1,
        );
        let shape = if square {
            ShapeSpec::Rect {
                min: (c.0 - size, c.1 - size),
                max: (c.0 + size, c.1 + size),
            }
        } else {
            ShapeSpec::Circle { c, r: size }
        };
        self.areas.push(("restricted", shape));
    }

    /// Where something moving at `vel` must be at t = 0 to be at the point a
    /// fraction `u` along the direct line when the plane would get there,
    /// flying `slack` times the straight-line time.
    fn aim(&self, u: f64, slack: f64, vel: (f64, f64)) -> (f64, f64) {
        let (a, g) = (self.gate_centre(self.start), self.gate_centre(self.goal));
        let x = (a.0 + u * (g.0 - a.0), a.1 + u * (g.1 - a.1));
        let t =
            u * ((g.0 - a.0).powi(2) + (g.1 - a.1).powi(2)).sqrt() * 3600.0 / self.speed_kt * slack;
        (x.0 - vel.0 * t / 3600.0, x.1 - vel.1 * t / 3600.0)
    }

    /// Turns a traffic draw into traffic: an intercept passes near the point
    /// a fraction `u` along the direct line at about the time the plane
    /// would get there.
    fn place_traffic(&mut self, t: TrafficGen) {
        let spec = match t {
            TrafficGen::Free(x) => x,
            TrafficGen::Intercept {
                u,
                jitter,
                slack,
                vel,
                track,
            } => {
                let (a, g) = (self.gate_centre(self.start), self.gate_centre(self.goal));
                let x = (
                    a.0 + u * (g.0 - a.0) + jitter.0,
                    a.1 + u * (g.1 - a.1) + jitter.1,
                );
                let d = ((x.0 - a.0).powi(2) + (x.1 - a.1).powi(2)).sqrt();
                let t_at = d * 3600.0 / self.speed_kt * slack;
                let at = |dt: f64| (x.0 + vel.0 * dt / 3600.0, x.1 + vel.1 * dt / 3600.0);
                match track {
                    None => TrafficSpec::Linear {
                        pos: at(-t_at),
                        vel,
                    },
                    Some((before, after)) => {
                        let (p0, p1) = (at(-before), at(after));
                        TrafficSpec::Track(vec![
                            (p0.0, p0.1, t_at - before),
                            (p1.0, p1.1, t_at + after),
                        ])
                    }
                }
            }
        };
        self.traffic.push(spec);
    }

    pub fn to_toml(&self) -> String {
        let mut t = String::new();
        let w = &mut t;
        writeln!(w, "name = \"prop\"").unwrap();
        writeln!(w, "[grid]").unwrap();
        writeln!(
            w,
            "cols = {}\nrows = {}\ncell_nmi = {}",
            self.cols,
            self.rows,
            f(self.cell)
        )
        .unwrap();
        let gates = [self.gate_cell(self.start), self.gate_cell(self.goal)];
        if self.map.iter().any(|&m| m != 0) {
            writeln!(w, "map = \"\"\"").unwrap();
            for r in (0..self.rows).rev() {
                let mut line = String::new();
                for c in 0..self.cols {
                    let m = self.map[(r * self.cols + c) as usize];
                    line.push(if gates.contains(&(c, r)) {
                        '.'
                    } else {
                        ['.', '#', '~'][m as usize]
                    });
                }
                writeln!(w, "{line}").unwrap();
            }
            writeln!(w, "\"\"\"").unwrap();
        }
        writeln!(w, "[aircraft]").unwrap();
        writeln!(w, "start = {}\ngoal = {}", pt(self.start), pt(self.goal)).unwrap();
        writeln!(w, "speed_kt = {}", f(self.speed_kt)).unwrap();
        if let Some(h) = self.initial_heading {
            writeln!(w, "initial_heading_deg = {}", f(h)).unwrap();
        }
        writeln!(w, "[limits]").unwrap();
        writeln!(w, "amax_deg = {}", f(self.amax)).unwrap();
        if let Some(d) = self.dmax {
            writeln!(w, "dmax_nmi = {}", f(d)).unwrap();
        }
        writeln!(w, "separation_nmi = {}", f(self.sep)).unwrap();
        writeln!(w, "[cost]").unwrap();
        writeln!(
            w,
            "turn_weight = {}\ndeviation_weight = {}",
            f(self.turn_weight),
            f(self.deviation_weight)
        )
        .unwrap();
        writeln!(w, "[search]").unwrap();
        writeln!(w, "neighborhood = {}", self.neighborhood).unwrap();
        writeln!(w, "time_slots = {}", self.time_slots).unwrap();
        if let Some(s) = self.time_step_s {
            writeln!(w, "time_step_s = {}", f(s)).unwrap();
        }
        for (kind, s) in &self.areas {
            writeln!(w, "[[restricted]]\nkind = \"{kind}\"\n{}", shape_toml(s)).unwrap();
        }
        for x in &self.weather {
            writeln!(w, "[[weather]]\n{}", shape_toml(&x.shape)).unwrap();
            if x.velocity != (0.0, 0.0) {
                writeln!(w, "velocity_kt = {}", pt(x.velocity)).unwrap();
            }
            if x.margin > 0.0 {
                writeln!(w, "margin_nmi = {}", f(x.margin)).unwrap();
            }
        }
        for x in &self.traffic {
            writeln!(w, "[[traffic]]").unwrap();
            match x {
                TrafficSpec::Linear { pos, vel } => {
                    writeln!(w, "position = {}\nvelocity_kt = {}", pt(*pos), pt(*vel)).unwrap()
                }
                TrafficSpec::Track(v) => writeln!(
                    w,
                    "track = [{}]",
                    v.iter()
                        .map(|q| format!("[{}, {}, {}]", f(q.0), f(q.1), f(q.2)))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
                .unwrap(),
            }
        }
        t
    }
}

/// A multiple of 0.5 in `[lo, hi]`.
fn half(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    let (a, b) = ((lo * 2.0).ceil() as i32, (hi * 2.0).floor() as i32);
    (a..=b).prop_map(|k| k as f64 * 0.5)
}

fn half_pt(w: f64, h: f64) -> impl Strategy<Value = (f64, f64)> {
    (half(0.0, w), half(0.0, h))
}

/// A gate: anywhere in the area, often on a cell's edge or centre, and
/// sometimes on the area's own edge.
fn gate(cols: u32, rows: u32, s: f64) -> impl Strategy<Value = (f64, f64)> {
    let frac = prop_oneof![Just(0.5), Just(0.0), Just(0.25), Just(0.99), Just(1.0)];
    (0..cols, 0..rows, frac.clone(), frac)
        .prop_map(move |(c, r, fx, fy)| ((c as f64 + fx) * s, (r as f64 + fy) * s))
}

/// A static area with "nice" coordinates (multiples of 0.5), so that
/// exact touches of corners and edges happen often.
fn area_shape(cols: u32, rows: u32, s: f64) -> impl Strategy<Value = ShapeSpec> {
    let (w, h) = (cols as f64 * s, rows as f64 * s);
    // Sizes in multiples of a quarter cell.
    let u = 0.25 * s;
    let units = move |lo: i32, hi: i32| (lo..=hi).prop_map(move |k| k as f64 * u);
    prop_oneof![
        (half_pt(w, h), units(2, 6), units(2, 6)).prop_map(|(m, dx, dy)| {
            ShapeSpec::Rect {
                min: m,
                max: (m.0 + dx, m.1 + dy),
            }
        }),
        (half_pt(w, h), units(1, 4)).prop_map(|(c, r)| ShapeSpec::Circle { c, r }),
        (
            half_pt(w, h),
            prop::collection::vec((units(-6, 6), units(-6, 6)), 2..=3)
        )
            .prop_map(|(q, rest)| {
                let mut v = vec![q];
                v.extend(rest.into_iter().map(|d| (q.0 + d.0, q.1 + d.1)));
                ShapeSpec::Polygon(v)
            }),
        prop::collection::vec((0..cols, 0..rows), 1..=4).prop_map(ShapeSpec::Cells),
    ]
}

fn area_kind() -> impl Strategy<Value = &'static str> {
    prop_oneof![Just("restricted"), Just("prohibited"), Just("danger")]
}

fn map(cols: u32, rows: u32, density: u8) -> impl Strategy<Value = Vec<u8>> {
    prop::collection::vec(0u8..100, (cols * rows) as usize).prop_map(move |v| {
        v.into_iter()
            .map(|x| {
                if x < density {
                    1
                } else if x < density + 4 {
                    2
                } else {
                    0
                }
            })
            .collect()
    })
}

fn blocker(s: f64) -> impl Strategy<Value = Option<(bool, f64, (f64, f64))>> {
    prop_oneof![
        1 => Just(None),
        2 => (
            any::<bool>(),
            prop_oneof![2 => Just(0.25 * s), 2 => Just(0.5 * s), 1 => Just(0.75 * s)],
            (half(-1.0, 1.0), half(-1.0, 1.0)),
        )
            .prop_map(Some),
    ]
}

fn amax() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(30.0),
        Just(45.0),
        Just(60.0),
        Just(90.0),
        Just(135.0),
        Just(180.0),
        Just(180.0),
    ]
}

fn dmax() -> impl Strategy<Value = Option<f64>> {
    prop_oneof![
        4 => Just(None),
        1 => Just(Some(0.0)),
        1 => Just(Some(0.5)),
        2 => Just(Some(1.0)),
        2 => Just(Some(1.5)),
        2 => Just(Some(2.0)),
        1 => Just(Some(3.0)),
    ]
}

fn initial_heading() -> impl Strategy<Value = Option<f64>> {
    prop_oneof![
        2 => Just(None),
        2 => (0..24).prop_map(|k| Some(k as f64 * 15.0)),
        1 => (0.0..360.0f64).prop_map(Some),
    ]
}

fn weights() -> impl Strategy<Value = (f64, f64)> {
    (
        prop_oneof![Just(0.0), Just(0.0), Just(0.01), Just(0.05)],
        prop_oneof![Just(0.0), Just(0.0), Just(0.02), Just(0.1)],
    )
}

fn neighborhood() -> impl Strategy<Value = u32> {
    prop_oneof![Just(8), Just(16), Just(32)]
}

fn grid() -> impl Strategy<Value = (u32, u32, f64)> {
    (3..=8u32, 3..=8u32, prop_oneof![Just(1.0), Just(2.0)])
}

/// A scenario where nothing moves: map cells, static areas of every shape
/// (one of them often across the direct line) and static weather (map `~`
/// cells and shapes of every kind grown by a margin).
pub fn static_spec() -> BoxedStrategy<Spec> {
    grid()
        .prop_flat_map(|(cols, rows, s)| {
            let static_weather = (
                area_shape(cols, rows, s),
                prop_oneof![Just(0.0), Just(0.25), Just(0.5)],
            )
                .prop_map(|(shape, margin)| WeatherSpec {
                    shape,
                    velocity: (0.0, 0.0),
                    margin,
                });
            (
                (gate(cols, rows, s), gate(cols, rows, s), initial_heading()),
                (amax(), dmax(), weights(), neighborhood()),
                map(cols, rows, 7),
                prop::collection::vec((area_kind(), area_shape(cols, rows, s)), 0..=2),
                blocker(s),
                prop::collection::vec(static_weather, 0..=1),
            )
                .prop_map(
                    move |(
                        (start, goal, ih),
                        (amax, dmax, (tw, dw), nb),
                        map,
                        areas,
                        blocker,
                        weather,
                    )| {
                        let mut spec = Spec {
                            cols,
                            rows,
                            cell: s,
                            start,
                            goal,
                            speed_kt: 450.0,
                            initial_heading: ih,
                            amax,
                            dmax,
                            sep: 5.0,
                            turn_weight: tw,
                            deviation_weight: dw,
                            neighborhood: nb,
                            time_slots: 8,
                            time_step_s: None,
                            map,
                            areas,
                            weather,
                            traffic: Vec::new(),
                        };
                        spec.place_blocker(blocker);
                        spec
                    },
                )
        })
        .boxed()
}

/// Another aircraft with continuous random motion (so that separation
/// distances never tie exactly with the limit), mostly one aimed at the
/// direct route.
fn traffic(w: f64, h: f64) -> impl Strategy<Value = TrafficGen> {
    let pos = (-2.0..w + 2.0, -2.0..h + 2.0);
    let vel = (-240.0..240.0f64, -240.0..240.0f64);
    prop_oneof![
        1 => (pos.clone(), vel.clone())
            .prop_map(|(pos, vel)| TrafficGen::Free(TrafficSpec::Linear { pos, vel })),
        1 => (
            // One to three points (one: an aircraft seen at one instant).
            prop::collection::vec((pos, 20.0..200.0f64), 1..=3),
            -60.0..120.0f64,
        )
            .prop_map(|(pts, t0)| {
                let mut t = t0;
                TrafficGen::Free(TrafficSpec::Track(
                    pts.into_iter()
                        .map(|((x, y), dt)| {
                            let q = (x, y, t);
                            t += dt;
                            q
                        })
                        .collect(),
                ))
            }),
        4 => (
            0.0..1.0f64,
            (-1.0..1.0f64, -1.0..1.0f64),
            0.8..1.6f64,
            vel,
            prop_oneof![
                2 => Just(None),
                1 => (5.0..100.0f64, 5.0..100.0f64).prop_map(Some),
            ],
        )
            .prop_map(|(u, jitter, slack, vel, track)| TrafficGen::Intercept {
                u,
                jitter,
                slack,
                vel,
                track,
            }),
    ]
}

/// A scenario with (mostly) 1-2 traffic and maybe a moving weather disc or
/// rectangle, mostly aimed at the direct route and slow enough that they
/// bind, plus a few static obstacles.
pub fn dynamic_spec() -> BoxedStrategy<Spec> {
    grid()
        .prop_flat_map(|(cols, rows, s)| {
            let (w, h) = (cols as f64 * s, rows as f64 * s);
            let moving_weather = (
                prop_oneof![
                    (0.0..w, 0.0..h).prop_map(|c| (false, c)),
                    (0.0..1.0f64, 0.8..1.6f64).prop_map(|c| (true, c)),
                ],
                0.3..1.2f64,
                (-150.0..150.0f64, -150.0..150.0f64),
                prop_oneof![Just(0.0), Just(0.2)],
            );
            (
                (gate(cols, rows, s), gate(cols, rows, s), initial_heading()),
                (amax(), dmax(), weights(), neighborhood()),
                (
                    60.0..360.0f64,
                    0.3..2.0f64,
                    prop_oneof![Just(1u32), Just(2), Just(3), Just(4), Just(8)],
                    prop_oneof![Just(None), (2.0..40.0f64).prop_map(Some)],
                ),
                map(cols, rows, 8),
                prop::collection::vec((area_kind(), area_shape(cols, rows, s)), 0..=1),
                prop::option::weighted(0.4, blocker(s)),
                prop::collection::vec(moving_weather, 0..=1),
                prop_oneof![
                    1 => prop::collection::vec(traffic(w, h), 0..=0),
                    5 => prop::collection::vec(traffic(w, h), 1..=2),
                ],
            )
                .prop_map(
                    move |(
                        (start, goal, ih),
                        (amax, dmax, (tw, dw), nb),
                        (speed, sep, slots, step),
                        map,
                        areas,
                        blocker,
                        weather,
                        traffic,
                    )| {
                        let mut spec = Spec {
                            cols,
                            rows,
                            cell: s,
                            start,
                            goal,
                            speed_kt: speed,
                            initial_heading: ih,
                            amax,
                            dmax,
                            sep,
                            turn_weight: tw,
                            deviation_weight: dw,
                            neighborhood: nb,
                            time_slots: slots,
                            time_step_s: step,
                            map,
                            areas,
                            weather: Vec::new(),
                            traffic: Vec::new(),
                        };
                        spec.place_blocker(blocker.flatten());
                        for ((aimed, c), r, velocity, margin) in weather {
                            // An aimed storm is where the plane would be, a
                            // fraction `c.0` along the direct line at about
                            // `c.1` times the straight-line time.
                            let c = if aimed {
                                spec.aim(c.0, c.1, velocity)
                            } else {
                                c
                            };
                            // A disc or, when the draw's radius is small, a rectangle.
                            let shape = if r < 0.5 {
                                ShapeSpec::Rect {
                                    min: (c.0 - 2.0 * r, c.1 - r),
                                    max: (c.0 + r, c.1 + r),
                                }
                            } else {
                                ShapeSpec::Circle { c, r }
                            };
                            spec.weather.push(WeatherSpec {
                                shape,
                                velocity,
                                margin,
                            });
                        }
                        for t in traffic {
                            spec.place_traffic(t);
                        }
                        spec
                    },
                )
        })
        .prop_filter("something moves", |s| {
            !s.traffic.is_empty() || !s.weather.is_empty()
        })
        .boxed()
}
