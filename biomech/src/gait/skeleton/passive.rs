//! The chapter's passive joint moments (double exponential with damping).

use serde::{Deserialize, Serialize};

use super::N_JOINTS;

/// The chapter's passive joint moment `M = k1 e^(−k2(θ−θ2)) − k3 e^(−k4(θ1−θ)) − c θ'`
/// (θ in rad, M in N m, positive in the direction of increasing θ), nominal range θ2 < θ < θ1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PassiveMoment {
    pub k1: f64,
    pub k2: f64,
    pub k3: f64,
    pub k4: f64,
    pub theta1: f64,
    pub theta2: f64,
    pub c: f64,
}

/// Passive damping for every joint, N m s/rad (REFERENCE-DATA §3: "about 0.1").
pub const PASSIVE_DAMPING: f64 = 0.1;

impl PassiveMoment {
    pub fn moment(&self, theta: f64, dtheta: f64) -> f64 {
        self.elastic(theta) - self.c * dtheta
    }
    pub fn elastic(&self, theta: f64) -> f64 {
        self.k1 * (-self.k2 * (theta - self.theta2)).exp() - self.k3 * (-self.k4 * (self.theta1 - theta)).exp()
    }

    // Anderson & Pandy (1999), J Biomech Eng / Comput Methods Biomech Biomed Eng, in their form
    // M = k1 e^(k2(q-θ2)) + k3 e^(k4(q-θ1)) with (k1, k2, k3, k4, θ1, θ2), rewritten in the
    // chapter's form for flexion-positive angles: the positive (lower-limit) term becomes
    // k1 e^(-k2(θ-θ2)), the negative (upper-limit) term -k3 e^(-k4(θ1-θ)).

    /// Hip flexion: AP1999 hip (−2.44, 5.05, 1.51, −21.88, −0.6981, 1.81): range −40°..104°.
    pub fn hip_flexion() -> Self {
        Self { k1: 1.51, k2: 21.88, theta2: -0.6981, k3: 2.44, k4: 5.05, theta1: 1.81, c: PASSIVE_DAMPING }
    }
    /// Knee flexion (flexion positive; AP1999's knee angle is extension positive, so θ = −q):
    /// AP1999 knee (−6.09, 33.94, 11.03, −11.33, −2.40, 0.13): range −7.4°..137.5° flexion.
    pub fn knee_flexion() -> Self {
        Self { k1: 6.09, k2: 33.94, theta2: -0.13, k3: 11.03, k4: 11.33, theta1: 2.40, c: PASSIVE_DAMPING }
    }
    /// Ankle dorsiflexion: AP1999 ankle (−2.03, 38.11, 0.18, −12.12, −0.74, 0.52):
    /// range −42° (plantarflexion) .. 30° (dorsiflexion).
    pub fn ankle_dorsiflexion() -> Self {
        Self { k1: 0.18, k2: 12.12, theta2: -0.74, k3: 2.03, k4: 38.11, theta1: 0.52, c: PASSIVE_DAMPING }
    }
    /// Hip abduction: AP1999 hip ad/abduction (−0.03, 14.94, 0.03, −14.94, −0.5, 0.5),
    /// symmetric, so the same for abduction positive: range ±28.6°.
    pub fn hip_abduction() -> Self {
        Self { k1: 0.03, k2: 14.94, theta2: -0.5, k3: 0.03, k4: 14.94, theta1: 0.5, c: PASSIVE_DAMPING }
    }
    /// Audu (1985) / Davy & Audu (1987) hip set as quoted in REFERENCE-DATA §3 (k = 2.6, 5.8,
    /// 8.7, 1.3, θ1 = 0.95, θ2 = 0.1744). Not used: in the flexion-positive convention it gives
    /// about 4.6 N m at 0° (its angle is not our hip flexion; the convention could not be
    /// recovered), and its nominal range 10°..54° does not contain upright standing.
    pub fn audu1985_hip() -> Self {
        Self { k1: 2.6, k2: 5.8, k3: 8.7, k4: 1.3, theta1: 0.95, theta2: 0.1744, c: PASSIVE_DAMPING }
    }
}

/// Which passive moment acts at the swing ankle.
///
/// The chapter's set (Anderson & Pandy's single-joint ankle, as at the stance ankle) holds the ankle only near
/// the ends of its range. That is right where the model's muscles carry the rest: the stance leg has the soleus
/// and the gastrocnemius, whose passive fibres pull as the ankle dorsiflexes and the knee extends. The chapter's
/// swing leg has no plantarflexor, so nothing but gravity turns its foot down: late in swing, as the knee
/// extends, the reference needs a plantarflexing moment of up to 2.25 N m that no swing muscle can give
/// (README, "Walking"), the foot stays 5-10 deg too dorsiflexed and the heel strikes early. Riener & Edrich's
/// moment is the measured passive moment of all the ankle's structures, the plantarflexors' stretch included,
/// and it grows as the knee extends (the biarticular gastrocnemius), so it stands in for the swing leg's
/// missing plantarflexors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum SwingAnklePassive {
    /// [`riener_edrich_1999_ankle`] with the chapter's damping.
    #[default]
    RienerEdrich1999,
    /// The chapter's set: [`PassiveMoment::ankle_dorsiflexion`], as at the stance ankle.
    Chapter,
}

/// Passive ankle moment of Riener & Edrich (1999, J Biomech 32:539-544, ten healthy subjects, the ankle's
/// double exponential with its knee-angle coupling), N m, dorsiflexing positive, from the dorsiflexion angle
/// `theta_ankle` and the knee flexion angle `theta_knee` (rad; the paper's fit is in degrees and its signs are
/// turned here to dorsiflexion positive, as Miller et al. 2012 used it):
/// `M = e^(-7.9763 - 0.1949 a + 0.0008 k) - e^(2.1016 + 0.0843 a - 0.0176 k) + 1.792`, `a`, `k` in degrees.
/// With the knee straight it is zero at 18 deg plantarflexion (the relaxed foot's rest) and -6.4 N m at 0 deg;
/// with the knee flexed 60 deg it is zero near 5.5 deg plantarflexion. No damping: the caller adds the chapter's.
///
/// Not conservative: it depends on the knee angle, but nothing acts back on the knee (the gastrocnemius it stands in
/// for would also flex it), so the passive field has no potential and a knee-ankle loop can do net work. Kept as the
/// paper fits it, at the ankle only; the energy test of the passive skeleton (tests/test_gait.py) adds its work.
pub fn riener_edrich_1999_ankle(theta_ankle: f64, theta_knee: f64) -> f64 {
    let (a, k) = (theta_ankle.to_degrees(), theta_knee.to_degrees());
    (-7.9763 - 0.1949 * a + 0.0008 * k).exp() - (2.1016 + 0.0843 * a - 0.0176 * k).exp() + 1.792
}

/// The passive moments of the seven joints, in the order of [`JOINT_NAMES`].
pub fn passive_set() -> [PassiveMoment; N_JOINTS] {
    let (a, k, h) = (PassiveMoment::ankle_dorsiflexion(), PassiveMoment::knee_flexion(), PassiveMoment::hip_flexion());
    [a, k, h, PassiveMoment::hip_abduction(), h, k, a]
}
