# Build and test the book, then publish it to GitHub Pages.
# Same steps as .ci/run: Python 3.11, Chromium for the end-to-end tests, `make test`, `make book`.
# The build runs in a Debian (bookworm) container with Python 3.11 on the Ubuntu runner, because
# the e2e tests use Debian's `chromium` package (Ubuntu's `chromium` is a snap wrapper that does not
# work in CI containers); this is the same browser the project is developed against.
name: book

on:
  push:
    branches: [main]
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

concurrency:
  group: pages-${{ github.ref }}
  cancel-in-progress: true

jobs:
  build:
    runs-on: ubuntu-latest
    container:
      image: python:3.11-bookworm
    env:
      OMP_NUM_THREADS: "1"
      CI: "true"
      REQUIRE_BROWSER: "1"
    steps:
      - uses: actions/checkout@v4
      - name: Install Chromium (Debian package)
        run: bash scripts/ensure_chromium.sh
      - name: Test (unit tests, notebooks, end-to-end book tests)
        run: make test
      - name: Build the book
        run: make book
      - name: Upload the book as the Pages artifact
        if: github.event_name != 'pull_request'
        uses: actions/upload-pages-artifact@v3
        with:
          path: _build/html

  deploy:
    if: github.event_name != 'pull_request'
    needs: build
    runs-on: ubuntu-latest
    permissions:
      pages: write
      id-token: write
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - name: Deploy to GitHub Pages
        id: deployment
        uses: actions/deploy-pages@v4
