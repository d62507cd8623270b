//! Errors of the model: refused parameters at construction, failures while integrating.

/// The parameters cannot make a model.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ModelError {
    /// A parameter is out of range or inconsistent.
    #[error("{what}: {reason}")]
    Invalid {
        /// Which parameter, e.g. "lashing 'L1' stiffness".
        what: String,
        /// Why it was refused.
        reason: String,
    },
    /// The mass matrix is not positive definite.
    #[error("the mass matrix is singular: every section needs positive mass and inertias")]
    SingularMass,
    /// Some direction has no stiffness at all on a level deck, so no equilibrium is defined.
    #[error(
        "the trailer is not held in every direction on a level still deck: nothing is stiff along {dof}: no support has friction and tangential stiffness there and no lashing pulls along it; give the supports friction or the lashings pretension"
    )]
    Unrestrained {
        /// A coordinate along which nothing holds the trailer.
        dof: String,
    },
    /// No static equilibrium was found on a level still deck.
    #[error(
        "the trailer finds no static equilibrium on a level deck (residual {residual:.3e} N after {iterations} Newton iterations): check that the supports carry it"
    )]
    NoEquilibrium {
        /// Newton iterations done.
        iterations: usize,
        /// Largest remaining generalised force, N or N·m.
        residual: f64,
    },
}

/// The integration had to stop.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum DynamicsError {
    /// A coordinate or rate became NaN or infinite.
    #[error("the state became non-finite at t = {t:.4} s: {dof} = {value}")]
    NonFinite {
        /// Time, s.
        t: f64,
        /// Name of the coordinate.
        dof: String,
        /// Its value.
        value: f64,
    },
    /// A coordinate left the plausible range: the trailer broke loose or the solver diverged.
    #[error(
        "the trailer ran away at t = {t:.4} s: {dof} = {value:.4} (limit ±{limit}); the lashings no longer hold it or the step is too large"
    )]
    Runaway {
        /// Time, s.
        t: f64,
        /// Name of the coordinate.
        dof: String,
        /// Its value (m or rad).
        value: f64,
        /// The limit it passed.
        limit: f64,
    },
    /// A ship-motion sample was unusable.
    #[error("ship-motion sample at t = {t:.4} s is unusable: {reason}")]
    BadShipSample {
        /// Sample time, s.
        t: f64,
        /// What is wrong with it.
        reason: String,
    },
}
