//! The messages of the Elm shape: an [`Action`] goes into `update` (what the
//! user asked for, time passing, or what an effect found), and an [`Effect`]
//! comes out (the I/O that `update` asks the event loop to do for it).

use skyroute_core::scenario::Scenario;
use std::path::PathBuf;
use std::time::Duration;

/// A compass direction for the cursor and panning.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dir {
    North,
    South,
    East,
    West,
}

/// Everything the user can ask for, and what comes back from effects.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    Quit,
    ToggleHelp,
    Step,
    StepMany,
    StepBack,
    ToggleRun,
    RunToEnd,
    Restart,
    /// Show the search's open and closed sets once it has ended.
    ToggleSets,
    /// Scroll the help screen by this many lines.
    HelpScroll(i16),
    /// Change Amax by this many degrees and replan.
    Amax(f64),
    /// Change Dmax by this many nmi and replan.
    Dmax(f64),
    DmaxToggle,
    /// Change the separation limit by this many nmi and replan.
    Separation(f64),
    TogglePlay,
    /// Move the flight's clock by this many seconds.
    Scrub(f64),
    /// Multiply the playback speed.
    Speed(f64),
    Rewind,
    ToggleInspect,
    Move(Dir),
    /// Zoom in (`true`) or out.
    Zoom(bool),
    Fit,
    SetStart,
    SetGoal,
    ToggleCell,
    Random,
    Save,
    Reload,
    /// Wall-clock time has passed (animation and playback).
    Tick(Duration),
    /// What [`Effect::Save`] did: the file written, or why not.
    Saved(PathBuf, Result<(), String>),
    /// What [`Effect::Reload`] read: the scenario (boxed, as it is large),
    /// or why it could not.
    Loaded(Result<Box<Scenario>, String>),
}

/// What `update` asks the event loop to do: the I/O it does not do itself.
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    /// Write this text to this file, atomically; answered by [`Action::Saved`].
    Save(PathBuf, String),
    /// Read the scenario file again; answered by [`Action::Loaded`].
    Reload(PathBuf),
    /// Leave the UI.
    Quit,
}
