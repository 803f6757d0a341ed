//! The flight's playback: play and pause, scrubbing the clock, the speed,
//! rewinding, and the clock's tick. The simulator replans in flight at each
//! forecast update; the replans go to the event log.

use crate::ui::app::{App, Event, EventKind, Playback};
use skyroute_core::search::SearchOptions;
use skyroute_core::simulation::Simulator;
use std::time::Duration;

/// Plays or pauses; a flight that has arrived plays again from t = 0.
pub(super) fn toggle_play(app: &mut App) {
    if let Some(p) = ensure_playback(app) {
        if p.sim.now() >= p.sim.arrival_s() {
            app.playback = None;
            if let Some(p) = ensure_playback(app) {
                p.playing = true;
            }
        } else {
            p.playing = !p.playing;
        }
    }
}

pub(super) fn scrub(app: &mut App, dt: f64) {
    let t = app.display_time() + dt;
    fly_to(app, t);
}

pub(super) fn speed(app: &mut App, k: f64) {
    if let Some(p) = app.playback.as_mut() {
        p.speed = (p.speed * k).clamp(1.0, 256.0);
    } else {
        app.message = Some("Space starts the flight".into());
    }
}

pub(super) fn rewind(app: &mut App) {
    app.playback = None;
}

/// Moves a playing flight's clock on by `dt` at its speed.
pub(super) fn tick(app: &mut App, dt: Duration) {
    if let Some(p) = app.playback.as_ref()
        && p.playing
    {
        let t = p.sim.now() + dt.as_secs_f64() * p.speed;
        fly_to(app, t);
    }
}

/// The playback, started (paused at t = 0) if there is none.
fn ensure_playback(app: &mut App) -> Option<&mut Playback> {
    if app.playback.is_none() {
        match Simulator::new(&app.scenario, SearchOptions::default()) {
            Ok(sim) => {
                if !sim.has_route() {
                    app.message = Some("no route to fly".into());
                    return None;
                }
                app.playback = Some(Playback {
                    sim,
                    playing: false,
                    speed: 8.0,
                    ghost: None,
                });
            }
            Err(e) => {
                app.message = Some(e.to_string());
                return None;
            }
        }
    }
    app.playback.as_mut()
}

/// Moves the flight's clock to `t`, logging any replans.
fn fly_to(app: &mut App, t: f64) {
    let t = t.max(0.0);
    if app.playback.as_ref().is_some_and(|p| t < p.sim.now()) {
        // Time only runs forward in the simulator: fly again from 0.
        let playing = app.playback.as_ref().is_some_and(|p| p.playing);
        app.playback = None;
        if let Some(p) = ensure_playback(app) {
            p.playing = playing;
        }
    }
    let Some(p) = ensure_playback(app) else {
        return;
    };
    let before_route = p.sim.route().0.to_vec();
    let before_now = p.sim.now();
    let logs: Vec<String> = match p.sim.advance(t) {
        Ok(replans) => replans
            .iter()
            .map(|r| {
                format!(
                    "t={:.0}s {}: {}",
                    r.from_s,
                    r.reason,
                    r.cost.map_or("no route".into(), |c| format!("cost {c:.2}"))
                )
            })
            .collect(),
        Err(e) => vec![e.to_string()],
    };
    if p.sim.now() >= p.sim.arrival_s() {
        p.playing = false;
    }
    if p.sim.route().0 != before_route.as_slice() {
        // The route flown before the update is the ghost now.
        p.ghost = Some(before_route);
    }
    // The conflicts that began since the last tick, on the track as it
    // now stands (an update may have changed what lies ahead).
    let begun: Vec<Event> = p
        .sim
        .flight()
        .conflicts
        .iter()
        .filter(|c| {
            let now = p.sim.now();
            (c.from_s > before_now || (before_now == 0.0 && c.from_s == 0.0 && now > 0.0))
                && c.from_s <= now
        })
        .map(|c| Event {
            kind: EventKind::Conflict,
            text: format!(
                "t={:.0}s conflict: {} {} (worst {:.2} nmi at {:.0} s)",
                c.from_s,
                c.kind.as_str(),
                c.with,
                c.worst_nmi,
                c.at_s
            ),
        })
        .collect();
    for l in logs {
        app.log(l);
    }
    for e in begun {
        app.log_event(e);
    }
}
