"""The solver warnings of a run: ``runs.solver_warnings_json``.

``summary.json``'s ``solver_warnings`` ({study id: [warning, ...]}) as JSON text; NULL for
a run recorded before this revision (its warnings are unknown, not none).

Revision ID: 0002
Revises: 0001
Create Date: 2026-12-22
"""

import sqlalchemy as sa
from alembic import op

revision = "0002"
down_revision = "0001"
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table("runs") as batch:
        batch.add_column(sa.Column("solver_warnings_json", sa.Text, nullable=True))


def downgrade() -> None:
    with op.batch_alter_table("runs") as batch:
        batch.drop_column("solver_warnings_json")
