"""ncsmac: the project's MAC machines as GNU Radio blocks (docs/radios.md).

node_mac and gateway_mac wrap a node or the gateway of any protocol of `ncsmac protocols`.
"""

from .ncsmac_python import gateway_mac, node_mac

__all__ = ["gateway_mac", "node_mac"]
