export { default as project } from '../../static/example/project.json?raw';
export { default as ts } from '../../static/example/ts.csv?raw';
export { default as incl } from '../../static/example/incl.csv?raw';
/** the example's design axis when static/example/axis.xml exists at build time */
export const axis: string | undefined = Object.values(import.meta.glob<string>('../../static/example/axis.xml', { query: '?raw', import: 'default', eager: true }))[0];
