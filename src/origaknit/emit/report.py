"""The fold report's two files (:mod:`origaknit.analysis.report` works it out)."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..knit.chart import Chart
    from .job import RenderJob


def report_markdown(chart: Chart, job: RenderJob) -> bytes:
    return str(job.report(chart).to_markdown()).encode("utf-8")


def report_json(chart: Chart, job: RenderJob) -> bytes:
    return str(job.report(chart).to_json()).encode("utf-8")
