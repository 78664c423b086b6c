"""First-party swath-fe exporter plugins (one module per format)."""
