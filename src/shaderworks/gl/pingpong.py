"""Feedback (ping-pong) render targets: a target that keeps its previous frame.

A :class:`FeedbackTarget` is two :class:`~shaderworks.gl.targets.RenderTarget` of the same
shape. Each frame, :meth:`FeedbackTarget.advance` swaps them: the one drawn last frame
becomes :attr:`~FeedbackTarget.previous` (read-only this frame) and the other becomes
:attr:`~FeedbackTarget.current`, which this frame's passes draw into. A pass can therefore
sample the target it draws into and read the last frame, with no read-write hazard.

Both targets are made once and reused every frame (no allocation per frame, so a long
animation holds exactly two targets); they are deleted like every GL object, through the
session's deferred deletion, when the holder drops them or calls :meth:`release`.
"""

from __future__ import annotations

from collections.abc import Sequence

from shaderworks.gl.context import get_context
from shaderworks.gl.targets import RenderTarget

Colour = tuple[float, float, float, float]


class FeedbackTarget:
    """Two render targets swapped each frame: ``current`` is drawn, ``previous`` is read."""

    def __init__(
        self,
        size: tuple[int, int],
        colors: Sequence[tuple[str, str]],
        *,
        depth: bool = True,
        name: str = "feedback",
        initial: Colour = (0.0, 0.0, 0.0, 0.0),
    ) -> None:
        """``initial`` is what :attr:`previous` holds before the first frame was drawn."""
        self.name = name
        self.initial = initial
        self.current = RenderTarget(size, colors, depth=depth, name=name)
        try:
            self.previous = RenderTarget(size, colors, depth=depth, name=name)
        except BaseException:
            self.current.release()
            raise
        self.reset()

    @property
    def size(self) -> tuple[int, int]:
        return self.current.size

    def reset(self) -> None:
        """Back to before the first frame: both textures hold ``initial`` (depth 1)."""
        for target in (self.current, self.previous):
            target.framebuffer.clear(*self.initial, depth=1.0)

    def advance(self, *, keep: bool) -> None:
        """Start a frame: last frame's content becomes :attr:`previous`.

        ``keep``: the frame's first pass into the target does not clear it, so
        :attr:`current` starts as a copy of the last frame (colours and depth), as a target
        without feedback would.
        """
        self.current, self.previous = self.previous, self.current
        if keep:
            get_context().copy_framebuffer(self.current.framebuffer, self.previous.framebuffer)

    def release(self) -> None:
        self.current.release()
        self.previous.release()


__all__ = ["FeedbackTarget"]
