"""Perception lab tools: refitting the correction models, measuring perception against the truth."""
