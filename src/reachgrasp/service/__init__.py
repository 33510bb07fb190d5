"""The planning service: ``reachgrasp serve`` answers plan, rank and scene-update requests
over HTTP/JSON (:mod:`.app`, schema in :mod:`.schema`, worker pool in :mod:`.pool`)."""
