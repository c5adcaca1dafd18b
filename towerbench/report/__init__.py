"""What was measured: run directories gathered into rows, the summary tables, the README's claims, checks of rows."""
