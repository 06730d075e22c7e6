//! Relays (docs/decentralized.md §15): a robot forwards what it heard — cells its teammates
//! learned, and their latest positions, goals, claims and final reports — to teammates that
//! may not have heard it, so that knowledge crosses a chain of robots A–B–C where A and C never
//! hear each other.
//!
//! **Who may lack it.** A robot cannot know what a teammate heard. It knows where its
//! teammates said they were, and its radio's rated range (`Relay::range`). It forwards an item
//! that came from teammate `s` (standing at `p`) when some *other* teammate it is in contact
//! with (heard in its last two rounds, not lapsed) last said it was farther than the range from
//! `p`: that teammate could not have heard `s`. With an infinite range nobody ever lacks
//! anything, so a perfect radio relays nothing and decides exactly as the team planner. Under
//! a line-of-sight model or frame loss the guess errs toward not relaying (a frame blocked or
//! lost inside the range is not forwarded); the catch-up exchange remains for those.
//!
//! **At most once per robot.** A cell is marked for relaying when it is new to this robot,
//! which happens once; a teammate's state is forwarded once per round it was said in (`sent`).
//! So every item crosses each robot at most once and the flood ends.
//!
//! **Under the MTU.** Relays travel as [`Message::Relay`](crate::wire::Message::Relay): up to
//! [`MAX_STATES`] states and as many cells as fit in one body, one message per send; the rest
//! waits for the next send.
//!
//! **Never against a robot's own knowledge.** A relayed state is taken only if it is newer than
//! everything this robot heard from that teammate, directly (its link's count) or taken in (its
//! roster); it is then taken in as a late report. Relayed cells merge like a catch-up answer,
//! filling unknown cells only.

use crate::grid::{Cell, Dims};
use crate::sense::AgentId;
use crate::wire::{DirtySet, RELAYED_LEN};

use super::{Mate, Standing};

/// States one relay message carries at most.
pub const MAX_STATES: usize = 8;

/// What a robot forwards. On the serial line (`serial::Setup::relay`) it is its variant's
/// index, in this order.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
pub enum RelayPolicy {
    /// Nothing: a robot repeats nothing it heard.
    #[default]
    Off,
    /// Cells its teammates learned (map deltas and catch-up answers).
    Deltas,
    /// Cells, and its teammates' latest positions, goals, claims and final reports.
    All,
}

impl RelayPolicy {
    /// Its name on the command line and in outputs.
    pub const fn name(self) -> &'static str {
        match self {
            RelayPolicy::Off => "off",
            RelayPolicy::Deltas => "deltas",
            RelayPolicy::All => "all",
        }
    }

    /// The policy of a name (`off`, `deltas`, `all`).
    pub fn from_name(s: &str) -> Option<Self> {
        match s {
            "off" => Some(RelayPolicy::Off),
            "deltas" => Some(RelayPolicy::Deltas),
            "all" => Some(RelayPolicy::All),
            _ => None,
        }
    }
}

/// One robot's relay state, inside its [`Link`](super::Link): the policy and range, the cells
/// still to forward and the round of each teammate's state last forwarded.
#[derive(Clone, Debug)]
pub struct Relay<const PEERS: usize, const WORDS: usize> {
    policy: RelayPolicy,
    /// The radio's rated range in Manhattan cells; `None`: infinite (nothing is relayed).
    range: Option<u16>,
    /// Cells learned from teammates, still to forward.
    pub(super) cells: DirtySet<WORDS>,
    /// The round of each teammate's state last forwarded (0: none).
    sent: [u32; PEERS],
}

impl<const PEERS: usize, const WORDS: usize> Relay<PEERS, WORDS> {
    /// Relays off.
    pub const fn new() -> Self {
        Relay {
            policy: RelayPolicy::Off,
            range: None,
            cells: DirtySet::new(),
            sent: [0; PEERS],
        }
    }

    /// Sets the policy and the radio's rated range (`None`: infinite).
    pub fn set(&mut self, policy: RelayPolicy, range: Option<u32>) {
        self.policy = policy;
        self.range = range.map(|r| u16::try_from(r).unwrap_or(u16::MAX));
    }

    /// The policy.
    pub const fn policy(&self) -> RelayPolicy {
        self.policy
    }

    /// True if cells wait to be forwarded.
    pub fn has_pending(&self) -> bool {
        !self.cells.is_empty()
    }

    /// True if some teammate other than `me` and `from` that this robot is in contact with
    /// (heard in the last two rounds before `now`, not lapsed) said it stood farther than the
    /// range from `at`, where `from` was: it could not have heard `from`.
    pub(super) fn someone_lacks(
        &self,
        me: AgentId,
        from: AgentId,
        at: Cell,
        now: u32,
        dims: Dims,
        mates: &mut dyn Iterator<Item = (AgentId, Mate)>,
    ) -> bool {
        if self.policy == RelayPolicy::Off {
            return false;
        }
        let Some(range) = self.range else {
            return false;
        };
        for (k, m) in mates {
            if k != me
                && k != from
                && m.standing == Standing::Heard
                && m.heard.saturating_add(2) >= now
                && dims.manhattan(m.pos, at) > u32::from(range)
            {
                return true;
            }
        }
        false
    }

    /// True if teammate `j`'s state of `round` is to be forwarded now (states are relayed,
    /// and not yet this one); marks it forwarded.
    pub(super) fn take_state(&mut self, j: AgentId, round: u32) -> bool {
        if self.policy != RelayPolicy::All || round == 0 {
            return false;
        }
        match self.sent.get_mut(j) {
            Some(s) if *s < round => {
                *s = round;
                true
            }
            _ => false,
        }
    }
}

impl<const PEERS: usize, const WORDS: usize> Default for Relay<PEERS, WORDS> {
    fn default() -> Self {
        Self::new()
    }
}

/// The room for the states of one relay message.
pub(super) type StateBytes = [u8; MAX_STATES * RELAYED_LEN];
