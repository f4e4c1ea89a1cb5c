"""HTTP API v1: one router per resource, plus the WebSocket."""
