# sweep python-data-scaling: submitted as a dict by the Python client's worked example (docs/python.md),
# from docs/sweeps/data-scaling-maze5.yaml with the changes the script makes
# regenerate: PYTHONPATH=build/python /usr/bin/python3 client/python/examples/novelty_vs_data.py --coordinator HOST:PORT --token USER_TOKEN --out novelty-vs-data.png
