"""Campaigns: a grid of runs (worlds, capture scenarios or generated problems × planners or
variants × options × seeds) on Dask, appended to a resumable SQLite store.

Modules: ``spec`` (the campaign file), ``store`` (the SQLite store), ``run`` (execution and
summary).
"""

from __future__ import annotations

from freefloat.campaign.run import CampaignError, CampaignOutcome, run_campaign, summarize

__all__ = ["CampaignError", "CampaignOutcome", "run_campaign", "summarize"]
