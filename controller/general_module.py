"""The homogeneous module controller of the general protocol (issue 11).

One hormone kind does the work: every period each module sends, on each connector, a
*tree* hormone with its own orientation and the branches it heard on its other
connectors. A leaf's branch is complete at once; a branch of height h is complete after
h periods, so a module holds the whole tree (rooted at itself) after as many periods as
its eccentricity, at most the tree's diameter D. From that view every module computes
the same things with the same deterministic rules:

* the **head**: the tree centre; of two centres the one with the smaller canonical code,
  then the smaller IMU orientation;
* the **signature**: a hash of the canonical code of the tree rooted at the head, the
  same for every module and for any numbering of the same assembly (same connectors
  mated, same relative orientations), different for different assemblies;
* its **role ID**: the path of head-side connectors from the head (``H``, ``H/B``,
  ``H/B/F``…): unique in the robot (each step is a different connector) and stable
  under renumbering; symmetric limbs differ by their connectors, as in the thesis;
* its **id**: its rank in the depth-first walk from the head (head = 0), and its role
  (head / leg = one active connector / body).

Received branches stay valid for ``lifetime_periods`` periods (the hormone lifetime), so
a lost hormone does not make a neighbour vanish and a removed module is forgotten.
"""

from __future__ import annotations

from collections.abc import Mapping

from hormodular.controller.errors import OrientationError
from hormodular.controller.general_tree import (
    Branch,
    canonical_order,
    choose_head,
    role_paths,
    signature_of,
    tree_from_view,
)
from hormodular.controller.hormones import Hormone, HormoneKind
from hormodular.controller.module_id import UNCONNECTED_ID, module_id
from hormodular.controller.orientation import (
    DEFAULT_TOLERANCE_DEG,
    Orientation,
    relative_orientation,
)
from hormodular.controller.thesis_module import (
    ROLE_BODY,
    ROLE_HEAD,
    ROLE_LEG,
    ModuleBase,
    ModuleState,
)


class GeneralModule(ModuleBase):
    """One module's controller (general protocol). Same interface as :class:`Module`.

    Args:
        orientation: the module's IMU reading.
        lifetime_periods: periods a received branch stays valid (>= 1).
        tolerance_deg: relative-orientation tolerance.
        label: name for error messages only.
        known_configurations: signature -> configuration ID (default: the bundled role
            tables), only used to report a thesis configuration ID.
    """

    protocol = "general"

    def __init__(
        self,
        orientation: Orientation,
        *,
        lifetime_periods: int = 1,
        tolerance_deg: float = DEFAULT_TOLERANCE_DEG,
        label: str = "module",
        known_configurations: Mapping[str, int] | None = None,
    ):
        super().__init__(
            orientation, lifetime_periods=lifetime_periods, tolerance_deg=tolerance_deg, label=label
        )
        if known_configurations is None:
            from hormodular.controller.role_table import known_configurations as bundled

            known_configurations = bundled()
        self.known_configurations = dict(known_configurations)
        self.reset()

    def reset(self) -> None:
        """Forget everything (power-on state)."""
        self.clear_buffers()
        self.period = 0
        self._heard: dict[int, tuple[int, Branch, int]] = {}
        self._view_key: tuple[object, ...] | None = None
        self.state = ModuleState(UNCONNECTED_ID, 0, None, ROLE_HEAD, signature_of("<-|>"), "H")

    def known_modules(self) -> int:
        """How many modules (itself included) the module's current view holds."""
        return 1 + sum(branch.size() for _, branch, _ in self._heard.values())

    def process_hormones(self) -> ModuleState:
        """Read the input buffers, update the state, send the branches."""
        now = self.period
        for connector in self.connectors:
            for hormone in connector.inputs:
                if hormone.kind is HormoneKind.TREE:
                    self._heard[connector.index] = (hormone.source_connector, hormone.data[0], now)
            connector.inputs.clear()
        oldest = now - self.lifetime_periods
        self._heard = {c: v for c, v in self._heard.items() if v[2] > oldest}
        neighbours = {c: (rc, branch) for c, (rc, branch, _) in sorted(self._heard.items())}
        own = (self.orientation.roll_deg, self.orientation.pitch_deg, self.orientation.yaw_deg)
        for connector in self.connectors:
            children = tuple(
                (c, rc, branch) for c, (rc, branch) in neighbours.items() if c != connector.index
            )
            connector.outputs.append(
                Hormone(HormoneKind.TREE, connector.index, data=(Branch(own, children),))
            )
        key = tuple(neighbours.items())
        if key != self._view_key:
            self._view_key = key
            self.state = self._state_from_view(neighbours)
        self.period += 1
        return self.state

    def _state_from_view(self, neighbours: dict[int, tuple[int, Branch]]) -> ModuleState:
        try:
            tree = tree_from_view(self.orientation, neighbours)
            head, code = choose_head(tree, tolerance_deg=self.tolerance_deg)
            topology = module_id(
                {
                    c: (
                        rc,
                        relative_orientation(
                            c,
                            self.orientation,
                            Orientation(*b.orientation),
                            tolerance_deg=self.tolerance_deg,
                        ),
                    )
                    for c, (rc, b) in neighbours.items()
                }
            )
        except OrientationError as error:
            raise OrientationError(error.problem, source=self.label, field=error.field) from None
        signature = signature_of(code)
        if head == 0:
            role = ROLE_HEAD
        elif len(neighbours) == 1:
            role = ROLE_LEG
        else:
            role = ROLE_BODY
        return ModuleState(
            topology_id=topology,
            id=canonical_order(tree, head)[0],
            configuration_id=self.known_configurations.get(signature),
            role=role,
            signature=signature,
            role_id=role_paths(tree, head)[0],
        )
