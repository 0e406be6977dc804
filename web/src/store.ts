// IndexedDB persistence: one object store, a few keys (project, logs, last results).
const DB = 'shieldpose';
const STORE = 'kv';

function open(): Promise<IDBDatabase> {
  return new Promise((resolve, reject) => {
    const req = indexedDB.open(DB, 1);
    req.onupgradeneeded = () => req.result.createObjectStore(STORE);
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error);
  });
}

let dbp: Promise<IDBDatabase> | null = null;
const db = () => (dbp ??= open());

function tx<T>(mode: IDBTransactionMode, f: (s: IDBObjectStore) => IDBRequest<T> | void): Promise<T | undefined> {
  return db().then(
    (d) =>
      new Promise<T | undefined>((resolve, reject) => {
        const t = d.transaction(STORE, mode);
        const req = f(t.objectStore(STORE));
        t.oncomplete = () => resolve(req ? req.result : undefined);
        t.onerror = () => reject(t.error);
        t.onabort = () => reject(t.error);
      }),
  );
}

export const store = {
  get<T>(key: string): Promise<T | undefined> {
    return tx<T>('readonly', (s) => s.get(key) as IDBRequest<T>).catch(() => undefined);
  },
  set(key: string, value: unknown): Promise<void> {
    return tx('readwrite', (s) => {
      s.put(value, key);
    }).then(() => undefined, () => undefined);
  },
  clear(): Promise<void> {
    return tx('readwrite', (s) => {
      s.clear();
    }).then(() => undefined, () => undefined);
  },
};
