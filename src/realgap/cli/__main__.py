from realgap.cli import app

app()
