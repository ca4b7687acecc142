//! The contact histories of the grain pairs, stored narrow: the tangential spring displacement
//! of every pair in one array (24 bytes a pair, the only history the Hertz-Mindlin laws with
//! viscoelastic or no damping read), and the onset speed and Thornton-Ning maxima in a second
//! array kept only when the contact law reads them (hysteresis damping or Thornton-Ning). The
//! pair pass reads one history and writes one per touching pair, so a narrow record is less
//! memory traffic in the loop that bounds the grain step (docs/PERFORMANCE.md, grit-dem).
//! The values are those of [`ContactState`], bit for bit.

use crate::contact::{ContactModel, ContactState, Damping, NormalLaw};
use glam::DVec3;

/// Histories of the pairs of a `PairList`, indexed by pair.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PairHistory {
    /// Tangential spring displacement of each pair [m] (`ContactState::xi`).
    pub xi: Vec<DVec3>,
    /// (impact speed [m/s], largest overlap [m], force at the largest overlap [N]) of each
    /// pair when `keep_extra` is set (`ContactState::impact_speed`, `delta_max`, `f_max`);
    /// empty otherwise.
    pub extra: Vec<[f64; 3]>,
    /// True when the contact law reads the onset speed or the Thornton-Ning maxima, so
    /// `extra` is kept.
    pub keep_extra: bool,
}

impl PairHistory {
    /// Empty histories for a contact model (`keep_extra` set when the model reads more than
    /// the tangential spring).
    pub fn for_model(model: &ContactModel) -> Self {
        let keep_extra = model.normal == NormalLaw::ThorntonNing
            || matches!(
                model.damping,
                Damping::LankaraniNikravesh { .. } | Damping::Flores { .. }
            );
        Self {
            keep_extra,
            ..Self::default()
        }
    }

    /// Number of pairs held.
    pub fn len(&self) -> usize {
        self.xi.len()
    }

    /// True when no pair is held.
    pub fn is_empty(&self) -> bool {
        self.xi.is_empty()
    }

    /// Sets the number of pairs to `n`; new entries are zero.
    pub fn resize(&mut self, n: usize) {
        self.xi.resize(n, DVec3::ZERO);
        if self.keep_extra {
            self.extra.resize(n, [0.0; 3]);
        } else {
            self.extra.clear();
        }
    }

    /// The history of pair `k` as a `ContactState` with its `active` flag (fields not kept
    /// read as zero). `k` must be below `len()`.
    #[inline(always)]
    pub fn get(&self, k: usize, active: bool) -> ContactState {
        let [impact_speed, delta_max, f_max] = self.extra.get(k).copied().unwrap_or([0.0; 3]);
        ContactState {
            xi: self.xi[k],
            impact_speed,
            delta_max,
            f_max,
            active,
        }
    }

    /// Stores `s` as the history of pair `k` (`active` is kept by the caller). `k` must be
    /// below `len()`.
    #[inline(always)]
    pub fn set(&mut self, k: usize, s: &ContactState) {
        self.xi[k] = s.xi;
        if let Some(e) = self.extra.get_mut(k) {
            *e = [s.impact_speed, s.delta_max, s.f_max];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extra_kept_only_where_the_law_reads_it_and_round_trips() {
        let visco = ContactModel {
            damping: Damping::Viscoelastic { restitution: 0.5 },
            ..Default::default()
        };
        let ln = ContactModel {
            damping: Damping::LankaraniNikravesh { restitution: 0.5 },
            ..Default::default()
        };
        let tn = ContactModel {
            normal: NormalLaw::ThorntonNing,
            ..Default::default()
        };
        assert!(!PairHistory::for_model(&visco).keep_extra);
        assert!(!PairHistory::for_model(&ContactModel::default()).keep_extra);
        assert!(PairHistory::for_model(&ln).keep_extra);
        assert!(PairHistory::for_model(&tn).keep_extra);
        let s = ContactState {
            xi: DVec3::new(1e-7, -2e-7, 3e-9),
            impact_speed: 1.5,
            delta_max: 2e-6,
            f_max: 0.25,
            active: true,
        };
        let mut full = PairHistory::for_model(&tn);
        full.resize(3);
        full.set(1, &s);
        assert_eq!(full.get(1, true), s);
        assert_eq!(full.get(0, false), ContactState::default());
        // Without the extra array only the spring is kept; the rest reads as zero.
        let mut narrow = PairHistory::for_model(&visco);
        narrow.resize(3);
        narrow.set(2, &s);
        assert!(narrow.extra.is_empty());
        let back = narrow.get(2, true);
        assert_eq!((back.xi, back.impact_speed, back.f_max), (s.xi, 0.0, 0.0));
    }
}
