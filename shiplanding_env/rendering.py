"""Side view of the sea, the vessel and the quadrotor (pygame), for ``render()``."""

from __future__ import annotations

import math
import os

import numpy as np

from shiplanding_env.dynamics import rotation_matrix
from shiplanding_env.params import QuadrotorParams
from shiplanding_env.scenario import Scenario

WIDTH, HEIGHT = 720, 480
PIXELS_PER_METRE = 60.0
SEA_LEVEL_PX = 330  # screen row of z = 0

SKY = (205, 227, 245)
WATER = (40, 100, 170)
HULL = (90, 90, 100)
PAD = (250, 200, 40)
QUAD = (200, 30, 30)
REFERENCE = (30, 130, 30)
CREST = (30, 30, 160)
TEXT = (20, 20, 20)


class SideViewRenderer:
    """Draws the x-z plane through the vessel, camera centred between vessel and quadrotor."""

    def __init__(self, render_mode: str, fps: int) -> None:
        if render_mode == "rgb_array":
            os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
        import pygame

        self._pygame = pygame
        pygame.font.init()
        self.render_mode = render_mode
        self.fps = fps
        self.font = pygame.font.Font(None, 22)
        self.window = None
        self.clock = None
        self.surface = pygame.Surface((WIDTH, HEIGHT))

    def _to_screen(self, x: float, z: float, centre_x: float) -> tuple[int, int]:
        return (int(round(WIDTH / 2 + (x - centre_x) * PIXELS_PER_METRE)),
                int(round(SEA_LEVEL_PX - z * PIXELS_PER_METRE)))

    def draw(self, state: np.ndarray, t: float, scenario: Scenario, params: QuadrotorParams):
        pygame = self._pygame
        surf = self.surface
        surf.fill(SKY)
        vessel_x, vessel_y = scenario.vessel.horizontal_position(t)
        centre_x = 0.5 * (vessel_x + float(np.clip(state[0], vessel_x - 4.0, vessel_x + 4.0)))
        screen = lambda x, z: self._to_screen(x, z, centre_x)  # noqa: E731

        # Sea surface along the line y = vessel_y.
        xs = centre_x + (np.arange(0, WIDTH + 4, 4) - WIDTH / 2) / PIXELS_PER_METRE
        surface = [screen(x, scenario.sea.elevation(x, vessel_y, t)) for x in xs]
        pygame.draw.polygon(surf, WATER, surface + [(WIDTH, HEIGHT), (0, HEIGHT)])

        # Reference altitude and crest height.
        deck = scenario.deck
        for z, colour, label in ((scenario.reference_altitude, REFERENCE, "A_ref"),
                                 (deck.crest_height, CREST, "MWH")):
            row = screen(0.0, z)[1]
            for x0 in range(0, WIDTH, 16):
                pygame.draw.line(surf, colour, (x0, row), (x0 + 8, row), 1)
            surf.blit(self.font.render(label, True, colour), (4, row - 16))

        # Vessel: hull under the deck, pad on top.
        deck_z = deck.height(t)
        left, top = screen(vessel_x - scenario.vessel.deck_radius, deck_z)
        right, _ = screen(vessel_x + scenario.vessel.deck_radius, deck_z)
        hull = [(left, top), (right, top), (right - 12, top + 30), (left + 12, top + 30)]
        pygame.draw.polygon(surf, HULL, hull)
        pad_l, _ = screen(vessel_x - scenario.vessel.pad_radius, deck_z)
        pad_r, _ = screen(vessel_x + scenario.vessel.pad_radius, deck_z)
        pygame.draw.line(surf, PAD, (pad_l, top), (pad_r, top), 5)

        # Quadrotor: arm along body x, thrust axis along body z, gear below.
        rot = rotation_matrix(*state[6:9])
        centre = state[:3]
        arm = rot[:, 0] * params.arm_length
        up = rot[:, 2]
        a = screen(*(centre - arm)[[0, 2]])
        b = screen(*(centre + arm)[[0, 2]])
        pygame.draw.line(surf, QUAD, a, b, 5)
        for end in (centre - arm, centre + arm):
            tip = end + 0.06 * up
            pygame.draw.line(surf, QUAD, screen(*end[[0, 2]]), screen(*tip[[0, 2]]), 2)
            pygame.draw.circle(surf, QUAD, screen(*tip[[0, 2]]), 5, 1)
        gear = centre - params.gear_height * up
        pygame.draw.line(surf, TEXT, screen(*centre[[0, 2]]), screen(*gear[[0, 2]]), 2)

        lines = (
            f"t = {t:5.2f} s   next deck peak in {deck.time_to_next_peak(t):4.2f} s"
            f"   (T_max = {deck.encounter_period:.2f} s)",
            f"height above deck {state[2] - deck_z:5.2f} m   horizontal offset "
            f"{math.hypot(state[0] - vessel_x, state[1] - vessel_y):5.2f} m",
        )
        for i, line in enumerate(lines):
            surf.blit(self.font.render(line, True, TEXT), (8, 8 + 20 * i))

        if self.render_mode == "human":
            if self.window is None:
                pygame.display.init()
                self.window = pygame.display.set_mode((WIDTH, HEIGHT))
                self.clock = pygame.time.Clock()
            self.window.blit(surf, (0, 0))
            pygame.event.pump()
            pygame.display.flip()
            self.clock.tick(self.fps)
            return None
        return np.transpose(np.array(pygame.surfarray.pixels3d(surf)), axes=(1, 0, 2)).copy()

    def close(self) -> None:
        if self.window is not None:
            self._pygame.display.quit()
            self.window = None
