//! The capability flags of `<CoSimulation>` (FMI 2.0 section 4.3.1), each declared once: the model's own
//! ([`Capabilities`], in its description) and the export layer's ([`LAYER`], the same for every FMU). The
//! XML writer writes them from here; the entry points of [`crate::instance`] that a flag speaks about name
//! it, and those whose behaviour a flag promises hold it at compile time.

/// The flags that depend on the model, declared once per model in its [`crate::Description`]: the XML,
/// the refusals of the entry points and their messages all read them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capabilities {
    /// The highest order of input derivatives the model uses (`fmi2SetRealInputDerivatives`; it reads
    /// them with [`crate::Values::input_derivative`] in its `do_step`). 0: `canInterpolateInputs="false"`
    /// and the function is refused; 1 or more: `canInterpolateInputs="true"`, and orders above this one are
    /// refused (FMI 2.0 has no attribute for the order a slave interpolates with; the documentation says it).
    pub input_derivative_order: u32,
    /// `maxOutputDerivativeOrder`: `fmi2GetRealOutputDerivatives` answers orders 1 to this one through
    /// [`crate::Model::output_derivatives`]; 0: the function is refused.
    pub max_output_derivative_order: u32,
}

impl Capabilities {
    /// Neither input nor output derivatives.
    pub const NONE: Capabilities = Capabilities { input_derivative_order: 0, max_output_derivative_order: 0 };

    /// `canInterpolateInputs`.
    pub fn can_interpolate_inputs(&self) -> bool {
        self.input_derivative_order > 0
    }
}

/// The flags that are the export layer's: what [`crate::instance`] does for every model, each true only
/// where the layer implements it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LayerCapabilities {
    /// `needsExecutionTool`: the binary is the whole model.
    pub needs_execution_tool: bool,
    /// `canHandleVariableCommunicationStepSize`: `fmi2DoStep` takes any finite step > 0 that advances time.
    pub can_handle_variable_communication_step_size: bool,
    /// `canRunAsynchronuously` (the standard's spelling): `fmi2DoStep` returns only when the step is done, so
    /// no instance is ever in `stepInProgress`; `fmi2CancelStep` is never legal and `fmi2GetStatus` has no
    /// `fmi2DoStepStatus`.
    pub can_run_asynchronuously: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`: instances share nothing but the read-only tables.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canNotUseMemoryManagementFunctions`: `fmi2Instantiate` ignores `allocateMemory`/`freeMemory`.
    pub can_not_use_memory_management_functions: bool,
    /// `canGetAndSetFMUstate`: `fmi2GetFMUstate`, `fmi2SetFMUstate`, `fmi2FreeFMUstate`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate`: `fmi2SerializedFMUstateSize`, `fmi2SerializeFMUstate`, `fmi2DeSerializeFMUstate`.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative`: `fmi2GetDirectionalDerivative` is refused.
    pub provides_directional_derivative: bool,
}

/// The export layer's flags.
pub const LAYER: LayerCapabilities = LayerCapabilities {
    needs_execution_tool: false,
    can_handle_variable_communication_step_size: true,
    can_run_asynchronuously: false,
    can_be_instantiated_only_once_per_process: false,
    can_not_use_memory_management_functions: true,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
    provides_directional_derivative: false,
};

impl LayerCapabilities {
    /// How many of [`LayerCapabilities::attributes`] come before the model's `canInterpolateInputs` and
    /// `maxOutputDerivativeOrder` in the schema's attribute order.
    pub const BEFORE_MODEL: usize = 2;

    /// (attribute, value) in the schema's attribute order, the model's two left out (they come after the
    /// first [`LayerCapabilities::BEFORE_MODEL`]).
    pub const fn attributes(&self) -> [(&'static str, bool); 8] {
        [
            ("needsExecutionTool", self.needs_execution_tool),
            ("canHandleVariableCommunicationStepSize", self.can_handle_variable_communication_step_size),
            ("canRunAsynchronuously", self.can_run_asynchronuously),
            ("canBeInstantiatedOnlyOncePerProcess", self.can_be_instantiated_only_once_per_process),
            ("canNotUseMemoryManagementFunctions", self.can_not_use_memory_management_functions),
            ("canGetAndSetFMUstate", self.can_get_and_set_fmu_state),
            ("canSerializeFMUstate", self.can_serialize_fmu_state),
            ("providesDirectionalDerivative", self.provides_directional_derivative),
        ]
    }
}
