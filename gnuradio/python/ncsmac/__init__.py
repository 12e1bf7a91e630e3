"""ncsmac: the project's MAC machines and radio stack as GNU Radio blocks (docs/radios.md).

node_mac and gateway_mac wrap a node or the gateway of any protocol of `ncsmac protocols`;
phy_tx and phy_rx are the GMSK PHY; channel_mixer is the virtual air at sample level;
pdu_counter counts messages per port (phy_rx's counts).
"""

from .ncsmac_python import gateway_mac, node_mac, pdu_counter
from .channel_mixer import channel_mixer
from .phy_rx import phy_rx
from .phy_tx import phy_tx
from . import air_trial, phy_format

__all__ = ["air_trial", "channel_mixer", "gateway_mac", "node_mac", "pdu_counter", "phy_format", "phy_rx", "phy_tx"]
