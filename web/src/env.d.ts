/// <reference types="vite/client" />
declare module '*?raw' {
  const s: string;
  export default s;
}
