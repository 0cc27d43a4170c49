//! The FMI 2.0 Co-Simulation interface: every `fmi2*` function an importer looks up, exported
//! from the same cdylib as the C API. The master sets the cutter's penetration (and lateral
//! position) each communication step and reads normal force, energy and chip area back.
//!
//! Each export checks its component against a registry of live instances (so a call after
//! `fmi2FreeInstance` gets `fmi2Error`, not a crash), checks the calling sequence against its
//! mask (`instance::allowed`), runs inside `catch_unwind`, and logs a failure through the
//! importer's logger as `"%s"` + text. Model-Exchange-only functions return `fmi2Error` with a
//! log line. The rules themselves live in the pointer-free `instance` module.
#![allow(non_snake_case, non_camel_case_types, non_upper_case_globals)]
// For `#[unsafe(no_mangle)]` and the call of the importer's logger: pointers are turned into
// references only through `ffi_ptr`.
#![allow(unsafe_code)]

pub mod instance;
pub mod uri;
pub mod variables;

use crate::ffi_ptr;
use instance::{CallResult, Instance, Snapshot, Status, Value, allowed, error};
use std::collections::BTreeSet;
use std::ffi::{CString, c_char, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Mutex;
use variables::{LOG_CATEGORIES, guid};

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;
pub type fmi2Status = c_int;
pub type fmi2Type = c_int;
pub type fmi2StatusKind = c_int;

pub const fmi2OK: fmi2Status = 0;
pub const fmi2Warning: fmi2Status = 1;
pub const fmi2Discard: fmi2Status = 2;
pub const fmi2Error: fmi2Status = 3;
pub const fmi2Fatal: fmi2Status = 4;
const FMI2_CO_SIMULATION: fmi2Type = 1;
const FMI2_DO_STEP_STATUS: fmi2StatusKind = 0;
const FMI2_LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
const FMI2_TERMINATED: fmi2StatusKind = 3;

pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
>;
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

#[repr(C)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocateMemory: fmi2CallbackAllocateMemory,
    pub freeMemory: fmi2CallbackFreeMemory,
    pub stepFinished: fmi2StepFinished,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

#[repr(C)]
pub struct fmi2EventInfo {
    pub newDiscreteStatesNeeded: fmi2Boolean,
    pub terminateSimulation: fmi2Boolean,
    pub nominalsOfContinuousStatesChanged: fmi2Boolean,
    pub valuesOfContinuousStatesChanged: fmi2Boolean,
    pub nextEventTimeDefined: fmi2Boolean,
    pub nextEventTime: fmi2Real,
}

/// Addresses of the live components: any other pointer passed in is refused. (FMU states are
/// checked against the set their component keeps.)
static LIVE_COMPONENTS: Mutex<BTreeSet<usize>> = Mutex::new(BTreeSet::new());

fn registry(set: &Mutex<BTreeSet<usize>>) -> std::sync::MutexGuard<'_, BTreeSet<usize>> {
    set.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The importer's logger and what it asked to see.
struct Logger {
    callback: unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
    environment: fmi2ComponentEnvironment,
    on: bool,
    categories: [bool; LOG_CATEGORIES.len()],
}

impl Logger {
    fn enabled(&self, category: &str) -> bool {
        category == "logStatusError"
            || self.on
                && LOG_CATEGORIES
                    .iter()
                    .zip(self.categories)
                    .any(|((name, _), on)| on && *name == category)
    }

    fn log(&self, instance: &str, status: Status, category: &str, message: &str) {
        if !self.enabled(category) {
            return;
        }
        let clean = |s: &str| CString::new(s.replace('\0', " ")).unwrap_or_default();
        let (instance, category, message) = (clean(instance), clean(category), clean(message));
        // SAFETY: the importer gave this logger at instantiation and it stays valid until
        // fmi2FreeInstance; every string passed is NUL-terminated and lives across the call;
        // the message goes as the argument of "%s", so no '%' in it is interpreted.
        unsafe {
            (self.callback)(
                self.environment,
                instance.as_ptr(),
                status as fmi2Status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        };
    }
}

/// What an `fmi2Component` points to.
struct Component {
    instance: Instance,
    logger: Logger,
    /// Strings handed out by fmi2GetString, kept until the next call.
    strings: Vec<CString>,
    /// FMU states this component made and has not freed.
    states: BTreeSet<usize>,
}

/// Runs `body` on the live component `c` after checking the calling sequence; a failure or a
/// caught panic is logged and becomes its status.
fn with_component(
    c: fmi2Component,
    function: &str,
    states_allowed: u32,
    body: impl FnOnce(&mut Component) -> CallResult,
) -> fmi2Status {
    if c.is_null() || !registry(&LIVE_COMPONENTS).contains(&(c as usize)) {
        return fmi2Error;
    }
    let Some(component) = ffi_ptr::read_mut(c as *mut Component) else {
        return fmi2Error;
    };
    component
        .logger
        .log(&component.instance.name, Status::Ok, "logCalls", function);
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        component
            .instance
            .check_state(function, states_allowed)
            .and_then(|()| body(component))
    }));
    match outcome {
        Ok(Ok(())) => fmi2OK,
        Ok(Err(failure)) => {
            let category = if failure.status >= Status::Error {
                "logStatusError"
            } else {
                "logStatusWarning"
            };
            component.logger.log(
                &component.instance.name,
                failure.status,
                category,
                &failure.message,
            );
            failure.status as fmi2Status
        }
        Err(_) => {
            component.instance.state = instance::State::Error;
            component.logger.log(
                &component.instance.name,
                Status::Error,
                "logStatusError",
                &format!("{function}: internal error (caught at the FMI boundary)"),
            );
            fmi2Error
        }
    }
}

/// Logs that a Model-Exchange-only function was called on this Co-Simulation FMU.
fn model_exchange_only(c: fmi2Component, function: &str) -> fmi2Status {
    with_component(c, function, allowed::RESET, |_| {
        Err(error(format!(
            "{function}: this FMU is Co-Simulation only; Model Exchange functions are not supported"
        )))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    catch_unwind(|| {
        instantiate(
            instanceName,
            fmuType,
            fmuGUID,
            fmuResourceLocation,
            functions,
            loggingOn,
        )
    })
    .unwrap_or(std::ptr::null_mut())
}

fn instantiate(
    name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    resources: fmi2String,
    functions: *const fmi2CallbackFunctions,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    // Without a logger nothing can be reported: the standard says to return NULL.
    let Some(callbacks) = ffi_ptr::read(functions) else {
        return std::ptr::null_mut();
    };
    let Some(callback) = callbacks.logger else {
        return std::ptr::null_mut();
    };
    let logger = Logger {
        callback,
        environment: callbacks.componentEnvironment,
        on: logging_on != 0,
        categories: [true; LOG_CATEGORIES.len()],
    };
    let text = |p: fmi2String| ffi_ptr::read_c_str(p).map(|s| s.to_string_lossy().into_owned());
    let name = text(name).unwrap_or_default();
    let refuse = |message: String| {
        logger.log(&name, Status::Error, "logStatusError", &message);
        std::ptr::null_mut()
    };
    if name.is_empty() {
        return refuse("fmi2Instantiate: instanceName is NULL or empty".into());
    }
    if fmu_type != FMI2_CO_SIMULATION {
        return refuse(format!(
            "fmi2Instantiate: fmuType {fmu_type}: this FMU supports Co-Simulation (1) only"
        ));
    }
    let expected = guid();
    match text(fmu_guid) {
        Some(g) if g == expected => {}
        other => {
            return refuse(format!(
                "fmi2Instantiate: GUID {other:?} does not match this binary's {expected}"
            ));
        }
    }
    let resource_dir = match text(resources) {
        None => None,
        Some(uri) => match uri::resource_dir(&uri) {
            Ok(dir) => Some(dir),
            Err(e) => {
                logger.log(
                    &name,
                    Status::Warning,
                    "logStatusWarning",
                    &format!("fmi2Instantiate: resources not used: {e}"),
                );
                None
            }
        },
    };
    logger.log(
        &name,
        Status::Ok,
        "logEvents",
        &format!("instantiated, resources {resource_dir:?}"),
    );
    let component = Box::into_raw(Box::new(Component {
        instance: Instance::new(name, resource_dir),
        logger,
        strings: Vec::new(),
        states: BTreeSet::new(),
    }));
    registry(&LIVE_COMPONENTS).insert(component as usize);
    component as fmi2Component
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    let status = with_component(c, "fmi2FreeInstance", allowed::FREE_INSTANCE, |component| {
        for state in std::mem::take(&mut component.states) {
            ffi_ptr::release(state as *mut Snapshot);
        }
        Ok(())
    });
    if status == fmi2OK && registry(&LIVE_COMPONENTS).remove(&(c as usize)) {
        // Drops the rig and joins its thread pool before the importer may unload us; a panic
        // there (a worker that panicked) stays on this side of the boundary.
        let _ = catch_unwind(AssertUnwindSafe(|| ffi_ptr::release(c as *mut Component)));
    }
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    with_component(
        c,
        "fmi2SetDebugLogging",
        allowed::DEBUG_LOGGING,
        |component| {
            let names = ffi_ptr::read_slice(categories, nCategories)
                .ok_or_else(|| error("fmi2SetDebugLogging: categories is NULL"))?;
            let mut chosen = [nCategories == 0; LOG_CATEGORIES.len()];
            for &name in names {
                let name = ffi_ptr::read_c_str(name)
                    .ok_or_else(|| error("fmi2SetDebugLogging: a category is NULL"))?
                    .to_string_lossy();
                let k = LOG_CATEGORIES
                    .iter()
                    .position(|(known, _)| *known == name)
                    .ok_or_else(|| {
                        error(format!(
                            "fmi2SetDebugLogging: unknown log category `{name}` (known: {})",
                            LOG_CATEGORIES
                                .iter()
                                .map(|(n, _)| *n)
                                .collect::<Vec<_>>()
                                .join(", ")
                        ))
                    })?;
                chosen[k] = true;
            }
            component.logger.on = loggingOn != 0;
            component.logger.categories = chosen;
            Ok(())
        },
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    with_component(
        c,
        "fmi2SetupExperiment",
        allowed::SETUP_EXPERIMENT,
        |component| {
            let stop = (stopTimeDefined != 0).then_some(stopTime);
            component.instance.setup_experiment(startTime, stop)
        },
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    with_component(
        c,
        "fmi2EnterInitializationMode",
        allowed::ENTER_INITIALIZATION_MODE,
        |component| {
            component.instance.enter_initialization_mode();
            Ok(())
        },
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    with_component(
        c,
        "fmi2ExitInitializationMode",
        allowed::EXIT_INITIALIZATION_MODE,
        |component| {
            component.instance.exit_initialization_mode()?;
            let scene = component.instance.scene();
            component.logger.log(
                &component.instance.name,
                Status::Ok,
                "logEvents",
                &format!(
                    "initialised: grain scale {}, block {} × {} m, seed {}",
                    scene.grain_scale, scene.block_width_m, scene.block_height_m, scene.seed
                ),
            );
            Ok(())
        },
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    with_component(c, "fmi2Terminate", allowed::TERMINATE, |component| {
        component.instance.terminate();
        Ok(())
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    with_component(c, "fmi2Reset", allowed::RESET, |component| {
        component.instance.reset();
        Ok(())
    })
}

/// The failure of an array argument `name` of `nvr` items that cannot be read.
fn bad_array(function: &str, name: &str, nvr: usize) -> instance::Failure {
    error(format!(
        "{function}: {name} is NULL or misaligned, or nvr = {nvr} is more than any array holds"
    ))
}

/// Reads `nvr` values of one base type into the caller's array.
fn get_values<T: Copy>(
    c: fmi2Component,
    function: &str,
    kind: &str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    convert: impl Fn(&Value, &mut Vec<CString>) -> T,
) -> fmi2Status {
    with_component(c, function, allowed::GET, |component| {
        let refs = ffi_ptr::read_slice(vr, nvr).ok_or_else(|| bad_array(function, "vr", nvr))?;
        if kind == "String" {
            component.strings.clear();
        }
        let mut values = Vec::with_capacity(nvr);
        for &r in refs {
            let v = component
                .instance
                .get(r, kind)
                .map_err(|f| error(format!("{function}: {}", f.message)))?;
            values.push(convert(v, &mut component.strings));
        }
        ffi_ptr::write_slice(value, &values)
            .ok_or_else(|| error(format!("{function}: value is NULL")))
    })
}

/// Writes `nvr` values of one base type from the caller's array.
fn set_values<T: Copy>(
    c: fmi2Component,
    function: &str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    convert: impl Fn(T) -> CallResult<Value>,
) -> fmi2Status {
    let states = allowed::SET_PARAMETER | allowed::SET_INPUT;
    with_component(c, function, states, |component| {
        let refs = ffi_ptr::read_slice(vr, nvr).ok_or_else(|| bad_array(function, "vr", nvr))?;
        let values =
            ffi_ptr::read_slice(value, nvr).ok_or_else(|| bad_array(function, "value", nvr))?;
        for (&r, &v) in refs.iter().zip(values) {
            component
                .instance
                .set(r, convert(v)?)
                .map_err(|f| error(format!("{function}: {}", f.message)))?;
        }
        Ok(())
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    get_values(c, "fmi2GetReal", "Real", vr, nvr, value, |v, _| match v {
        Value::Real(x) => *x,
        _ => f64::NAN,
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    get_values(
        c,
        "fmi2GetInteger",
        "Integer",
        vr,
        nvr,
        value,
        |v, _| match v {
            Value::Integer(n) => *n,
            _ => 0,
        },
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    get_values(
        c,
        "fmi2GetBoolean",
        "Boolean",
        vr,
        nvr,
        value,
        |v, _| match v {
            Value::Boolean(b) => (*b).into(),
            _ => 0,
        },
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    get_values(c, "fmi2GetString", "String", vr, nvr, value, |v, kept| {
        let text = match v {
            Value::String(s) => CString::new(s.replace('\0', " ")).unwrap_or_default(),
            _ => CString::default(),
        };
        kept.push(text);
        kept.last().map_or(std::ptr::null(), |s| s.as_ptr())
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    set_values(c, "fmi2SetReal", vr, nvr, value, |x| Ok(Value::Real(x)))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    set_values(c, "fmi2SetInteger", vr, nvr, value, |n| {
        Ok(Value::Integer(n))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    set_values(c, "fmi2SetBoolean", vr, nvr, value, |b| {
        Ok(Value::Boolean(b != 0))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    set_values(c, "fmi2SetString", vr, nvr, value, |s| {
        let text = ffi_ptr::read_c_str(s).ok_or_else(|| error("fmi2SetString: a value is NULL"))?;
        let text = text
            .to_str()
            .map_err(|_| error("fmi2SetString: a value is not UTF-8"))?;
        Ok(Value::String(text.to_string()))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    with_component(c, "fmi2DoStep", allowed::DO_STEP, |component| {
        component
            .instance
            .do_step(currentCommunicationPoint, communicationStepSize)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    with_component(c, "fmi2CancelStep", allowed::RESET, |_| {
        Err(error(
            "fmi2CancelStep: fmi2DoStep runs synchronously; there is no step to cancel",
        ))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    with_component(c, "fmi2GetStatus", allowed::STATUS, |_| {
        if s != FMI2_DO_STEP_STATUS {
            return Err(error(format!(
                "fmi2GetStatus: status kind {s} is not available"
            )));
        }
        ffi_ptr::write(value, fmi2OK).ok_or_else(|| error("fmi2GetStatus: value is NULL"))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_component(c, "fmi2GetRealStatus", allowed::STATUS, |component| {
        if s != FMI2_LAST_SUCCESSFUL_TIME {
            return Err(error(format!(
                "fmi2GetRealStatus: status kind {s} is not available"
            )));
        }
        ffi_ptr::write(value, component.instance.time())
            .ok_or_else(|| error("fmi2GetRealStatus: value is NULL"))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    with_component(c, "fmi2GetIntegerStatus", allowed::STATUS, |_| {
        Err(error(format!(
            "fmi2GetIntegerStatus: status kind {s} is not available"
        )))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    with_component(c, "fmi2GetBooleanStatus", allowed::STATUS, |component| {
        if s != FMI2_TERMINATED {
            return Err(error(format!(
                "fmi2GetBooleanStatus: status kind {s} is not available"
            )));
        }
        let terminated = component.instance.state == instance::State::Terminated;
        ffi_ptr::write(value, terminated.into())
            .ok_or_else(|| error("fmi2GetBooleanStatus: value is NULL"))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    with_component(c, "fmi2GetStringStatus", allowed::STATUS, |_| {
        Err(error(format!(
            "fmi2GetStringStatus: status kind {s} is not available"
        )))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    with_component(c, "fmi2SetRealInputDerivatives", allowed::RESET, |_| {
        Err(error(
            "fmi2SetRealInputDerivatives: canInterpolateInputs is false (inputs are joined by straight lines)",
        ))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    with_component(c, "fmi2GetRealOutputDerivatives", allowed::RESET, |_| {
        Err(error(
            "fmi2GetRealOutputDerivatives: maxOutputDerivativeOrder is 0",
        ))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    with_component(c, "fmi2GetDirectionalDerivative", allowed::RESET, |_| {
        Err(error(
            "fmi2GetDirectionalDerivative: providesDirectionalDerivative is false",
        ))
    })
}

/// Registers a new FMU state owned by `component` and returns its handle.
fn hand_out_state(component: &mut Component, snapshot: Snapshot) -> fmi2FMUstate {
    let state = Box::into_raw(Box::new(snapshot)) as usize;
    component.states.insert(state);
    state as fmi2FMUstate
}

/// The snapshot behind a state this component made.
fn own_state<'a>(component: &Component, state: fmi2FMUstate) -> CallResult<&'a Snapshot> {
    if !component.states.contains(&(state as usize)) {
        return Err(error(
            "the FMU state is NULL, freed, or from another instance",
        ));
    }
    ffi_ptr::read(state as *const Snapshot).ok_or_else(|| error("the FMU state is NULL"))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    with_component(c, "fmi2GetFMUstate", allowed::GET_FMU_STATE, |component| {
        let slot = ffi_ptr::read_mut(FMUstate)
            .ok_or_else(|| error("fmi2GetFMUstate: FMUstate is NULL"))?;
        let snapshot = component.instance.snapshot();
        // An existing state of ours is overwritten in place, as the standard allows.
        if component.states.contains(&(*slot as usize)) {
            let old = ffi_ptr::read_mut(*slot as *mut Snapshot)
                .ok_or_else(|| error("fmi2GetFMUstate: bad FMUstate"))?;
            *old = snapshot;
        } else {
            *slot = hand_out_state(component, snapshot);
        }
        Ok(())
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    with_component(c, "fmi2SetFMUstate", allowed::SET_FMU_STATE, |component| {
        let snapshot = own_state(component, FMUstate)
            .map_err(|f| error(format!("fmi2SetFMUstate: {}", f.message)))?;
        component.instance.restore(snapshot)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    with_component(c, "fmi2FreeFMUstate", allowed::SET_FMU_STATE, |component| {
        let slot = ffi_ptr::read_mut(FMUstate)
            .ok_or_else(|| error("fmi2FreeFMUstate: FMUstate is NULL"))?;
        if slot.is_null() {
            return Ok(());
        }
        let state = *slot as usize;
        if !component.states.remove(&state) {
            return Err(error(
                "fmi2FreeFMUstate: the state is freed or from another instance",
            ));
        }
        ffi_ptr::release(state as *mut Snapshot);
        *slot = std::ptr::null_mut();
        Ok(())
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    with_component(
        c,
        "fmi2SerializedFMUstateSize",
        allowed::SET_FMU_STATE,
        |component| {
            let bytes = own_state(component, FMUstate)?.to_bytes();
            ffi_ptr::write(size, bytes.len())
                .ok_or_else(|| error("fmi2SerializedFMUstateSize: size is NULL"))
        },
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    with_component(
        c,
        "fmi2SerializeFMUstate",
        allowed::SET_FMU_STATE,
        |component| {
            let bytes = own_state(component, FMUstate)?.to_bytes();
            if size < bytes.len() {
                return Err(error(format!(
                    "fmi2SerializeFMUstate: the buffer holds {size} bytes, {} are needed",
                    bytes.len()
                )));
            }
            let bytes: Vec<fmi2Byte> = bytes.into_iter().map(|b| b as fmi2Byte).collect();
            ffi_ptr::write_slice(serializedState, &bytes)
                .ok_or_else(|| error("fmi2SerializeFMUstate: serializedState is NULL"))
        },
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    with_component(
        c,
        "fmi2DeSerializeFMUstate",
        allowed::SET_FMU_STATE,
        |component| {
            let bytes = ffi_ptr::read_slice(serializedState, size)
                .ok_or_else(|| error("fmi2DeSerializeFMUstate: serializedState is NULL"))?;
            let bytes: Vec<u8> = bytes.iter().map(|&b| b as u8).collect();
            let snapshot = Snapshot::from_bytes(&bytes)
                .map_err(|f| error(format!("fmi2DeSerializeFMUstate: {}", f.message)))?;
            let slot = ffi_ptr::read_mut(FMUstate)
                .ok_or_else(|| error("fmi2DeSerializeFMUstate: FMUstate is NULL"))?;
            *slot = hand_out_state(component, snapshot);
            Ok(())
        },
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    model_exchange_only(c, "fmi2EnterEventMode")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    _eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    model_exchange_only(c, "fmi2NewDiscreteStates")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    model_exchange_only(c, "fmi2EnterContinuousTimeMode")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    _enterEventMode: *mut fmi2Boolean,
    _terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    model_exchange_only(c, "fmi2CompletedIntegratorStep")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetTime(c: fmi2Component, _time: fmi2Real) -> fmi2Status {
    model_exchange_only(c, "fmi2SetTime")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetContinuousStates(
    c: fmi2Component,
    _x: *const fmi2Real,
    _nx: usize,
) -> fmi2Status {
    model_exchange_only(c, "fmi2SetContinuousStates")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetDerivatives(
    c: fmi2Component,
    _derivatives: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    model_exchange_only(c, "fmi2GetDerivatives")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    _eventIndicators: *mut fmi2Real,
    _ni: usize,
) -> fmi2Status {
    model_exchange_only(c, "fmi2GetEventIndicators")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetContinuousStates(
    c: fmi2Component,
    _x: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    model_exchange_only(c, "fmi2GetContinuousStates")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    _x_nominal: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    model_exchange_only(c, "fmi2GetNominalsOfContinuousStates")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn instantiate_without_callbacks_or_logger_returns_null() {
        let guid = CString::new(guid()).unwrap();
        let null = fmi2Instantiate(
            c"a".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        );
        assert!(null.is_null());
        let no_logger = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        let c = fmi2Instantiate(
            c"a".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            &no_logger,
            0,
            0,
        );
        assert!(c.is_null());
    }

    #[test]
    fn calls_on_unknown_components_get_fmi2error() {
        let bogus = 0x1000 as fmi2Component;
        assert_eq!(fmi2DoStep(bogus, 0.0, 1.0, 1), fmi2Error);
        assert_eq!(fmi2Terminate(std::ptr::null_mut()), fmi2Error);
        fmi2FreeInstance(bogus); // refused, no crash
        assert_eq!(
            fmi2GetTypesPlatform(),
            c"default".as_ptr(),
            "a static string"
        );
    }
}
