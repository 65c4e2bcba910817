"""The first schema: runs, study times and check rows.

Revision ID: 0001
Revises:
Create Date: 2026-12-16
"""

import sqlalchemy as sa
from alembic import op

revision = "0001"
down_revision = None
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table(
        "runs",
        sa.Column("id", sa.Integer, primary_key=True, autoincrement=True),
        sa.Column("recorded_utc", sa.String(40), nullable=False),
        sa.Column("date_utc", sa.String(40)),
        sa.Column("git_commit", sa.String(64)),
        sa.Column("git_dirty", sa.Boolean),
        sa.Column("quick", sa.Boolean),
        sa.Column("python", sa.String(40)),
        sa.Column("packages_json", sa.Text, nullable=False),
        sa.Column("machine_json", sa.Text, nullable=False),
        sa.Column("command", sa.Text),
        sa.Column("wall_seconds", sa.Float),
        sa.Column("source", sa.Text),
        sa.PrimaryKeyConstraint("id", name="pk_runs"),
    )
    op.create_table(
        "study_times",
        sa.Column("run_id", sa.Integer, nullable=False),
        sa.Column("study", sa.String(255), nullable=False),
        sa.Column("seconds", sa.Float, nullable=False),
        sa.ForeignKeyConstraint(["run_id"], ["runs.id"], ondelete="CASCADE",
                                name="fk_study_times_run_id_runs"),
        sa.PrimaryKeyConstraint("run_id", "study", name="pk_study_times"),
    )
    op.create_table(
        "checks",
        sa.Column("run_id", sa.Integer, nullable=False),
        sa.Column("check_key", sa.String(512), nullable=False),
        sa.Column("seq", sa.Integer, nullable=False),
        sa.Column("case_name", sa.String(255), nullable=False),
        sa.Column("study", sa.String(255), nullable=False),
        sa.Column("check_name", sa.String(255), nullable=False),
        sa.Column("label", sa.String(255), nullable=False),
        sa.Column("quantity", sa.String(255), nullable=False),
        sa.Column("reference_kind", sa.String(40), nullable=False),
        sa.Column("reference_json", sa.Text),
        sa.Column("reference_value", sa.Float),
        sa.Column("computed_json", sa.Text),
        sa.Column("computed_value", sa.Float),
        sa.Column("error_json", sa.Text),
        sa.Column("error_value", sa.Float),
        sa.Column("tolerance_json", sa.Text, nullable=False),
        sa.Column("status", sa.String(8), nullable=False),
        sa.Column("message", sa.Text, nullable=False),
        sa.Column("expect", sa.String(16)),
        sa.Column("because", sa.Text),
        sa.ForeignKeyConstraint(["run_id"], ["runs.id"], ondelete="CASCADE",
                                name="fk_checks_run_id_runs"),
        sa.PrimaryKeyConstraint("run_id", "check_key", name="pk_checks"),
    )
    op.create_index("ix_checks_check_key_run_id", "checks", ["check_key", "run_id"])
    op.create_index("ix_checks_case_name_run_id", "checks", ["case_name", "run_id"])


def downgrade() -> None:
    op.drop_index("ix_checks_case_name_run_id", table_name="checks")
    op.drop_index("ix_checks_check_key_run_id", table_name="checks")
    op.drop_table("checks")
    op.drop_table("study_times")
    op.drop_table("runs")
