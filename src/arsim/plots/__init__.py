"""Figures of runs and studies (matplotlib, Agg backend): no physics here."""
