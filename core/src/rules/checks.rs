//! The checks of a move: Amax, Dmax, the static areas and weather, the
//! moving weather and separation, in that order; and the static cost that
//! H around the obstacles sums.

use super::{LIMIT_EPS, MoveCost, Nearby, Rule, Rules, StaticObstacles};
use crate::model::airspace::CellId;
use crate::model::geometry::{Vec2, point_segment_distance};

/// A move to judge: `dir` from a cell, leaving its centre `a` at time `t`
/// for the centre `b` of its target, reached at `tb` (`t + length /
/// speed`, as [`Rules::check`] computes it). `masks` are the cell's
/// [`StaticObstacles::masks`].
#[derive(Clone, Copy, Debug)]
pub struct Leg {
    /// The leaving cell's [`StaticObstacles::masks`]: bit `dir` for a static
    /// area, bit `32 + dir` for static weather.
    pub masks: u64,
    /// The move's direction, an index into `Rules::moves.moves`.
    pub dir: usize,
    /// The centre of the cell the move leaves, nmi.
    pub a: Vec2,
    /// When the move leaves `a`, seconds.
    pub t: f64,
    /// The centre of the move's target cell, nmi.
    pub b: Vec2,
    /// When the move reaches `b`, seconds: `t` plus the move table's length
    /// over the speed, or `t` itself where nothing moves.
    pub tb: f64,
}

impl Rules {
    /// Judges the move `dir` from `cell`, flown into with `incoming` (`None`
    /// at the start) and left at time `t`. `to` must be `target(cell, dir)`.
    /// Returns the move's cost, or the first rule it breaks, in the order
    /// Amax, Dmax, restricted, weather, separation.
    pub fn check(
        &self,
        cell: CellId,
        incoming: Option<usize>,
        dir: usize,
        to: CellId,
        t: f64,
    ) -> Result<MoveCost, Rule> {
        let (a, b) = (self.grid().centre(cell), self.grid().centre(to));
        self.check_at(cell, a, incoming, dir, b, t)
    }

    /// [`Rules::check`] for a caller that knows the centres `a` of `cell`
    /// and `b` of its target (the search's inner loop, which saves the
    /// divisions).
    #[inline]
    pub fn check_at(
        &self,
        cell: CellId,
        a: Vec2,
        incoming: Option<usize>,
        dir: usize,
        b: Vec2,
        t: f64,
    ) -> Result<MoveCost, Rule> {
        let turn_deg = self.turn_judged(incoming, dir);
        if turn_deg > self.limits.amax_deg + LIMIT_EPS {
            return Err(Rule::Amax);
        }
        // The arrival matters only where something moves.
        let tb = match self.time {
            Some(_) => t + self.table().step(dir).length_nmi / self.speed_nmi_s(),
            None => t,
        };
        let leg = Leg {
            masks: self.static_obstacles().masks(cell),
            dir,
            a,
            t,
            b,
            tb,
        };
        self.check_after_turn(&leg, turn_deg, None)
    }

    /// The turn the rules judge for move `dir` after `incoming`: the turn,
    /// or 0 where headings do not matter ([`Rules::heading_matters`]).
    #[inline]
    pub fn turn_judged(&self, incoming: Option<usize>, dir: usize) -> f64 {
        if self.heading_matters() {
            self.turn(incoming, dir)
        } else {
            0.0
        }
    }

    /// Bit `dir` set for every move that [`Rules::check`] lets pass its
    /// first test, the turn limit, after `incoming`: the search reads a
    /// move's Amax verdict from this mask.
    pub fn amax_mask(&self, incoming: Option<usize>) -> u32 {
        (0..self.moves().len())
            .filter(|&dir| self.turn_judged(incoming, dir) <= self.limits.amax_deg + LIMIT_EPS)
            .fold(0, |m, dir| m | 1 << dir)
    }

    /// Whether a cell lies beyond Dmax of the reference route, so that no
    /// move may end in it (the corridor's outside; false without Dmax).
    pub fn beyond_dmax(&self, cell: CellId) -> bool {
        self.limits
            .dmax_nmi
            .is_some_and(|d| self.deviation(cell) > d + LIMIT_EPS)
    }

    /// The deviation of a move's end `b` from the reference route, nmi (0
    /// where it does not matter), or `Err(Dmax)` beyond Dmax.
    #[inline(always)]
    fn deviation_within_dmax(&self, b: Vec2) -> Result<f64, Rule> {
        let deviation_nmi = if self.deviation_matters() {
            point_segment_distance(b, self.reference.0, self.reference.1)
        } else {
            0.0
        };
        if let Some(dmax) = self.limits.dmax_nmi
            && deviation_nmi > dmax + LIMIT_EPS
        {
            return Err(Rule::Dmax);
        }
        Ok(deviation_nmi)
    }

    /// What the move `dir` into the cell centred at `b`, from a cell with
    /// the static obstacle masks `masks`, costs whatever the heading and
    /// the time: its length and its deviation cost, or `None` where Dmax
    /// or a static obstacle rejects it. The same move by
    /// [`Rules::check_after_turn`] is rejected too, or costs at least as
    /// much: it adds the turn's cost to the length first, and a rounded
    /// sum never falls as a term grows. So the least sum of these costs
    /// along a path to the goal is a lower bound of any route's cost from
    /// there ([`crate::heuristic::around_obstacles`]).
    #[inline]
    pub fn static_cost(&self, masks: u64, dir: usize, b: Vec2) -> Option<f64> {
        self.static_cost_at(masks, dir, self.static_deviation(b)?)
    }

    /// The deviation of a move's end `b` from the reference route, nmi,
    /// as [`Rules::static_cost`] has it: `None` beyond Dmax.
    #[inline]
    pub(crate) fn static_deviation(&self, b: Vec2) -> Option<f64> {
        self.deviation_within_dmax(b).ok()
    }

    /// [`Rules::static_cost`] of a move whose end's
    /// [`Rules::static_deviation`] is `deviation_nmi`: for all the moves
    /// into one cell, which share it.
    #[inline]
    pub(crate) fn static_cost_at(&self, masks: u64, dir: usize, deviation_nmi: f64) -> Option<f64> {
        if StaticObstacles::blocked_by(masks, dir).is_some() {
            return None;
        }
        let length_nmi = self.table().step(dir).length_nmi;
        Some(self.static_move_cost(length_nmi, deviation_nmi))
    }

    /// The rest of [`Rules::check_at`] for a move whose turn, `turn_deg`
    /// (from [`Rules::turn_judged`]), is within Amax: Dmax, the static
    /// areas, weather and separation, and the cost. `near` is
    /// [`Rules::nearby`] at `a` and `t`, or `None` to test everything that
    /// moves; the verdict is the same.
    #[inline(always)]
    pub fn check_after_turn(
        &self,
        leg: &Leg,
        turn_deg: f64,
        near: Option<&Nearby>,
    ) -> Result<MoveCost, Rule> {
        let Leg {
            masks,
            dir,
            a,
            t,
            b,
            tb,
        } = *leg;
        let deviation_nmi = self.deviation_within_dmax(b)?;
        if let Some(rule) = StaticObstacles::blocked_by(masks, dir) {
            return Err(rule);
        }
        let length_nmi = self.table().step(dir).length_nmi;
        if self.time.is_some() {
            let (weather, traffic) = (&self.moving_weather, &self.traffic);
            match near {
                None => self.moving_verdict(a, t, b, tb, weather.iter(), traffic.iter())?,
                Some(n) if n.is_empty() => {}
                Some(n) => self.moving_verdict(
                    a,
                    t,
                    b,
                    tb,
                    n.weather.iter().map(|&i| &weather[i as usize]),
                    n.traffic.iter().map(|&i| &traffic[i as usize]),
                )?,
            }
        }
        Ok(self.move_cost(length_nmi, turn_deg, deviation_nmi))
    }

    /// Checks standing at the start at `t0`, for a route of no moves (start
    /// = goal): no traffic closer than the separation limit, no weather.
    pub fn check_start(&self) -> Result<(), Rule> {
        let p = self.grid().centre(self.start);
        if self.moving_weather().any(|w| w.covers(p, self.t0)) {
            return Err(Rule::Weather);
        }
        let sep = self.limits.separation_nmi;
        if self
            .traffic()
            .any(|x| x.position_at(self.t0).is_some_and(|q| (q - p).norm() < sep))
        {
            return Err(Rule::Separation);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::model::airspace::CellId;
    use crate::search::{Search, SearchOptions, Step};

    #[test]
    fn no_state_beyond_dmax_is_reached() {
        let rules = crate::rules::case1();
        let dmax = rules.limits.dmax_nmi.expect("case 1 has a Dmax");
        let beyond = (0..rules.grid().cell_count() as CellId).filter(|&c| rules.beyond_dmax(c));
        assert!(beyond.clone().count() > 100);
        assert!(beyond.clone().all(|c| rules.deviation(c) > dmax));
        let mut search = Search::new(rules.clone(), SearchOptions::default()).unwrap();
        while let Step::Expanded(_) = search.step() {}
        for (state, _, _) in search.reached() {
            let (cell, _, _) = search.decode(state);
            assert!(!rules.beyond_dmax(cell), "cell {cell}");
        }
        let mut free = rules.clone();
        free.limits.dmax_nmi = None;
        assert!((0..free.grid().cell_count() as CellId).all(|c| !free.beyond_dmax(c)));
    }
}
