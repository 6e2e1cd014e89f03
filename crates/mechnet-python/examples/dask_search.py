"""A topology search run as Dask tasks: each shard of the candidates is one task on the
cluster's workers, and the merge is the last step.

    python crates/mechnet-python/examples/dask_search.py networks/search.mnet 8

With a local cluster of two workers here; give `Client` a scheduler's address to use a real one.
"""

import sys

import mechnet


def shard(path: str, i: int, n: int) -> dict:
    # Each task compiles the file itself: a compiled module is not sent between processes.
    return mechnet.load(path).search(shard=(i, n), threads=1)


def run(path: str, shards: int, client) -> dict:
    futures = [client.submit(shard, path, i, shards, pure=False) for i in range(1, shards + 1)]
    return mechnet.merge(client.gather(futures))


if __name__ == "__main__":
    from dask.distributed import Client, LocalCluster

    path, shards = sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 4
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as cluster, Client(cluster) as client:
        result = run(path, shards, client)
    for s in result["searches"]:
        print(f"search {s['name']}: {s['candidates']} candidates, {s['feasible']} feasible")
        for r in s["ranking"]:
            print(f"  {r['rank']:>3}. {s['objective']} = {r['objective']:.5g}  {r['network']}")
