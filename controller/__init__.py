"""The controller: orientations, module IDs, hormones, the distributed controller,
gait tables and oscillators. Imports only numpy and yaml (through ``hormodular.robots``).
"""

from hormodular.controller.errors import ControllerError, GaitTableError, OrientationError
from hormodular.controller.gait_table import (
    FrequencyTable,
    GaitParameters,
    GaitTable,
    load_frequency_table,
    load_gait_table,
)
from hormodular.controller.hormones import Connector, Hormone, HormoneKind
from hormodular.controller.interface import (
    JOINT_LIMIT_DEG,
    KinematicRobotInterface,
    RobotInterface,
    check_joint_targets,
)
from hormodular.controller.modular_robot import ControllerRun, ModularRobot, StateChange
from hormodular.controller.module_id import (
    LEG_ID_BASE,
    UNCONNECTED_ID,
    decode_module_id,
    id_from_notation,
    id_to_notation,
    module_id,
    parse_id_notation,
    topology_ids,
)
from hormodular.controller.network import (
    DEFAULT_PROTOCOL,
    PROTOCOLS,
    Discovery,
    HormoneNetwork,
    ModuleRole,
    ProtocolName,
    discover,
)
from hormodular.controller.openloop import oscillators_for, run_open_loop
from hormodular.controller.orientation import Orientation, relative_orientation
from hormodular.controller.oscillator import (
    Oscillator,
    OscillatorLimitWarning,
    SinusoidalOscillator,
)
from hormodular.controller.tables import (
    bundled_frequency_table,
    bundled_gait_table,
    bundled_gait_tables,
)
from hormodular.controller.thesis_module import (
    CONFIGURATION_BY_LIMB_COUNT,
    CONFIGURATION_NAMES,
    Module,
    ModuleBase,
    ModuleState,
)

__all__ = [
    "CONFIGURATION_BY_LIMB_COUNT",
    "CONFIGURATION_NAMES",
    "DEFAULT_PROTOCOL",
    "JOINT_LIMIT_DEG",
    "LEG_ID_BASE",
    "PROTOCOLS",
    "UNCONNECTED_ID",
    "Connector",
    "ControllerError",
    "ControllerRun",
    "Discovery",
    "FrequencyTable",
    "GaitParameters",
    "GaitTable",
    "GaitTableError",
    "Hormone",
    "HormoneKind",
    "HormoneNetwork",
    "KinematicRobotInterface",
    "ModularRobot",
    "Module",
    "ModuleBase",
    "ModuleRole",
    "ModuleState",
    "Orientation",
    "OrientationError",
    "Oscillator",
    "OscillatorLimitWarning",
    "ProtocolName",
    "RobotInterface",
    "SinusoidalOscillator",
    "StateChange",
    "bundled_frequency_table",
    "bundled_gait_table",
    "bundled_gait_tables",
    "check_joint_targets",
    "decode_module_id",
    "discover",
    "id_from_notation",
    "id_to_notation",
    "load_frequency_table",
    "load_gait_table",
    "module_id",
    "oscillators_for",
    "parse_id_notation",
    "relative_orientation",
    "run_open_loop",
    "topology_ids",
]
