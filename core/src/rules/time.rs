//! Time: the time slots of the states where something moves, and the
//! verdict of the moving weather and traffic on a move, culled to what
//! may be near it.

use super::Rules;
use crate::model::airspace::{CellId, Traffic, TrafficBound, Weather, WeatherBound};
use crate::model::geometry::{TOUCH_EPS, Vec2};
use crate::rules::Rule;

/// Where something moves, the search keeps a time coordinate in its states:
/// `slot = floor((t - t_lb(cell)) / step_s)`, clamped to `0..slots`, where
/// `t_lb(cell)` is the earliest any route could arrive at the cell (the
/// straight line from the start at full speed). Of all the arrivals at one
/// (cell, heading, slot) only the cheapest is extended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeSlots {
    /// The width of a slot, seconds (greater than 0 in a scenario).
    pub step_s: f64,
    /// Slots per (cell, heading), 1 to
    /// [`MAX_TIME_SLOTS`](crate::scenario::MAX_TIME_SLOTS) in a scenario; the last
    /// holds every later arrival.
    pub slots: u32,
}

/// The moving weather and other aircraft that a move from one point at one
/// time may meet ([`Rules::nearby`]), by their indices.
#[derive(Clone, Debug, Default)]
pub struct Nearby {
    pub(super) weather: Vec<u32>,
    pub(super) traffic: Vec<u32>,
}

impl Nearby {
    /// Room for all that moves in `rules`, so that [`Rules::nearby`] does
    /// not allocate.
    pub fn reserve(&mut self, rules: &Rules) {
        self.weather.reserve(rules.moving_weather.len());
        self.traffic.reserve(rules.traffic.len());
    }

    /// Whether nothing that moves is near.
    pub fn is_empty(&self) -> bool {
        self.weather.is_empty() && self.traffic.is_empty()
    }
}

impl Rules {
    /// The earliest any route could reach a cell: `t_lb` of [`TimeSlots`].
    #[inline]
    pub fn earliest_arrival(&self, cell: CellId) -> f64 {
        self.earliest_arrival_from(self.grid().centre(self.start), self.grid().centre(cell))
    }

    /// [`Rules::earliest_arrival`] at the point `p`, for a caller that has
    /// the start's centre at hand (the search's inner loop).
    #[inline]
    pub fn earliest_arrival_from(&self, start_centre: Vec2, p: Vec2) -> f64 {
        self.t0 + (p - start_centre).norm() / self.speed_nmi_s()
    }

    /// The verdict of the moving weather and traffic given on the move
    /// from `a` at `t` to `b` at `tb`: weather first, then separation.
    #[inline(always)]
    pub(super) fn moving_verdict<'a>(
        &self,
        a: Vec2,
        t: f64,
        b: Vec2,
        tb: f64,
        mut weather: impl Iterator<Item = &'a (Weather, WeatherBound)>,
        mut traffic: impl Iterator<Item = &'a (Traffic, TrafficBound)>,
    ) -> Result<(), Rule> {
        if weather.any(|(w, bound)| {
            w.may_touch(bound, a, t, b, tb) && w.clearance(a, t, b, tb) <= TOUCH_EPS
        }) {
            return Err(Rule::Weather);
        }
        let sep = self.limits.separation_nmi;
        if traffic.any(|(x, bound)| {
            x.may_come_within(bound, sep, a, t, b, tb)
                && x.closest_approach(a, t, b, tb)
                    .is_some_and(|(dist, _)| dist < sep)
        }) {
            return Err(Rule::Separation);
        }
        Ok(())
    }

    /// Which moving weather and other aircraft some move from `a` (a cell
    /// centre) at time `t` may meet, into `near`: the others are certainly
    /// out of reach of every move from there, which
    /// [`Rules::check_after_turn`] then skips. The search asks once per
    /// expansion instead of testing each of its moves against everything
    /// that moves.
    pub fn nearby(&self, a: Vec2, t: f64, near: &mut Nearby) {
        near.weather.clear();
        near.traffic.clear();
        if self.time.is_none() {
            return;
        }
        // Bounds of every move's length and arrival time as the moves'
        // own tests compute them (`|b - a|` from rounded centres, `t +
        // length / speed`): the culls grow with both.
        let longest = self.table().longest_nmi();
        let len = longest * (1.0 + 1e-9) + 1e-9 * (a.amax() + longest);
        let tb = t + longest / self.speed_nmi_s();
        for (i, (w, bound)) in self.moving_weather.iter().enumerate() {
            if w.may_touch_from(bound, a, t, len, tb) {
                near.weather.push(i as u32);
            }
        }
        let sep = self.limits.separation_nmi;
        for (i, (x, bound)) in self.traffic.iter().enumerate() {
            if x.may_come_within_from(bound, sep, a, t, len, tb) {
                near.traffic.push(i as u32);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::{RandomSpec, random_scenario};
    use crate::rules::Leg;

    /// The rules' verdict on weather and separation, by the exact tests
    /// alone (no culls).
    fn exact_verdict(rules: &Rules, a: Vec2, t: f64, b: Vec2, tb: f64) -> Option<Rule> {
        let sep = rules.limits.separation_nmi;
        if rules
            .moving_weather()
            .any(|w| w.clearance(a, t, b, tb) <= TOUCH_EPS)
        {
            Some(Rule::Weather)
        } else if rules.traffic().any(|x| {
            x.closest_approach(a, t, b, tb)
                .is_some_and(|(d, _)| d < sep)
        }) {
            Some(Rule::Separation)
        } else {
            None
        }
    }

    #[test]
    fn culled_verdicts_are_the_exact_verdicts() {
        let mut rejected = [0u32; Rule::ALL.len()];
        let mut near = Nearby::default();
        let (mut left_out, mut tested) = (0, 0);
        for seed in 1..=4 {
            let spec = RandomSpec {
                seed,
                cols: 30,
                rows: 30,
                restricted: 2,
                weather: 4,
                traffic: 20,
            };
            let Ok(s) = random_scenario(&spec) else {
                continue;
            };
            let mut rules = Rules::for_scenario(&s).unwrap();
            for sep in [1.0, 5.0, 12.0] {
                rules.limits.separation_nmi = sep;
                for cell in 0..rules.grid().cell_count() as CellId {
                    for dir in 0..rules.moves().len() {
                        let Some(to) = rules.target(cell, dir) else {
                            continue;
                        };
                        let (a, b) = (rules.grid().centre(cell), rules.grid().centre(to));
                        for t in [0.0, 97.0, 233.5, 401.0] {
                            let tb = t + rules.table().step(dir).length_nmi / rules.speed_nmi_s();
                            let leg = Leg {
                                masks: rules.static_obstacles().masks(cell),
                                dir,
                                a,
                                t,
                                b,
                                tb,
                            };
                            let got = rules.check_after_turn(&leg, 0.0, None).err();
                            rules.nearby(a, t, &mut near);
                            let by_near = rules.check_after_turn(&leg, 0.0, Some(&near)).err();
                            let want = match rules.static_obstacles().blocks(cell, dir) {
                                Some(rule) => Some(rule),
                                None => exact_verdict(&rules, a, t, b, tb),
                            };
                            assert_eq!(got, want, "seed {seed} cell {cell} dir {dir} t {t}");
                            assert_eq!(by_near, want, "nearby: seed {seed} cell {cell} dir {dir}");
                            if let Some(rule) = got {
                                rejected[rule as usize] += 1;
                            }
                            let all = rules.traffic().len() + rules.moving_weather().len();
                            left_out += all - near.weather.len() - near.traffic.len();
                            tested += all;
                        }
                    }
                }
            }
        }
        // The comparison saw both kinds of rejection, and clear moves.
        assert!(rejected[Rule::Weather as usize] > 100);
        assert!(rejected[Rule::Separation as usize] > 100);
        // `nearby` leaves most of what moves out, yet no verdict changes.
        assert!(left_out * 2 > tested, "{left_out} of {tested}");
    }
}
