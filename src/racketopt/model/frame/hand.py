"""The hand: a grip spread over the end of the handle, a spring and a dashpot per unit length.

One hand covers about 10 cm of the handle (Cross, "Center of percussion of hand-held
implements", Am. J. Phys. 72, 2004), from :data:`GRIP_START` to :data:`GRIP_END` from the
butt. Over it the hand pushes back on the frame with ``k_h w + c_h w'`` per unit length,
``w`` the frame's displacement: the palm and fingers' tissue, and behind it the arm, as a
spring and a dashpot to ground. The ground is the arm, which in the 30 ms of a window
barely moves: the spring sets the slow return, the dashpot the loss of the frame's vibration
into the hand.

The totals (:data:`GRIP_STIFFNESS`, :data:`GRIP_DAMPING`) and their sources are in
docs/frame.md. A free racket (``model.frame.hand: free``) has neither.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...config.frame_section import HAND_DAMPING, HAND_STIFFNESS
from .beam import Beam

#: Where the hand holds the handle [m from the butt].
GRIP_START = 0.01
GRIP_END = 0.11
#: Total grip stiffness [N/m] and damping [N s/m] over the hand's length (``model.frame.hand_stiffness``,
#: ``hand_damping`` change them).
GRIP_STIFFNESS = HAND_STIFFNESS
GRIP_DAMPING = HAND_DAMPING


@dataclass(frozen=True)
class Grip:
    """A hand over ``[start, end]`` [m from the butt] with total stiffness [N/m] and damping [N s/m]."""

    start: float = GRIP_START
    end: float = GRIP_END
    stiffness: float = GRIP_STIFFNESS
    damping: float = GRIP_DAMPING

    def matrices(self, beam: Beam) -> tuple[np.ndarray, np.ndarray]:
        """The grip's stiffness and damping matrices over the beam's DOFs."""
        span = self.end - self.start
        band = beam.band_matrix(lambda x: np.full_like(x, 1.0 / span), self.start, self.end)
        return self.stiffness * band, self.damping * band
